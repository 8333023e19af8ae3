<?xml version="1.0" encoding="UTF-8" ?>
<!-- A box floating in still water (2D): 0.2 m x 0.1 m (drawn, 11 x 6 particles at dp 0.02), relative weight 0.5,
     released with its bottom at the still-water level in a 1.2 m tank of 0.4 m of water (DBC walls, three layers,
     hydrostatic initial density). It falls, heaves and settles where its weight equals the buoyancy: Archimedes'
     draft d = relativeweight x (H + dp), the body's particle volume being N dp^2 = (W + dp)(H + dp)
     (tests/test_floating_case.py; data/FloatingMotion.csv has the centre, velocity and force per part). -->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <rhopgradient value="2" bound="true" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.3" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.02">
                <pointref x="0" y="0" z="0" />
                <pointmin x="-0.5" y="0" z="-0.5" />
                <pointmax x="1.7" y="0" z="1.5" />
            </definition>
            <commands>
                <mainlist>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="1.2" y="2" z="0.4" />
                    </drawbox>
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | left | right | front | back</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="1.2" y="2" z="0.8" />
                        <layers vdp="0,1,2" />
                    </drawbox>
                    <setmkbound mk="50" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.5" y="-1" z="0.4" />
                        <size x="0.2" y="2" z="0.1" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="50" relativeweight="0.5" />
        </floatings>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="Symplectic" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="1" comment="Artificial" />
            <parameter key="Visco" value="0.05" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas et al. 2019" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RigidAlgorithm" value="1" />
            <parameter key="FtPause" value="0" />
            <parameter key="TimeMax" value="2.0" />
            <parameter key="TimeOut" value="0.05" />
            <simulationdomain>
                <posmin x="default" y="default" z="default" />
                <posmax x="default" y="default" z="default + 50%" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
