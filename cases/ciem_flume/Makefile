# CIEM barred beach (Altomare et al. 2023): gencase -> run -> gauges -> measure -> analyse (CSV + PNG).
#
#   make                      # DP 0.1, TMAX 24 s (4 periods; 1.9e4 particles, 6.5e4 steps: ~20-25 min on 2 cores)
#   make DP=0.05 TMAX=60      # finer / longer; the paper: DP=0.01 TMAX=200 T0=60 (1.44e6 particles: not on 2 cores)
#   make smoke                # CI: dp 0.2, 0.5 s simulated, checks that every CSV and PNG appears (~1 min)
#
# Outputs in $(OUT): ciem_BedWaveHeight.png (bed, H(x), crest/trough envelopes, breaking region),
# ciem_PhaseEta.png (phase-averaged eta at the named gauges), ciem_VelProfiles.png (time-averaged velocity,
# x = 49-64 m), ciem_MassTransport.png (the paper's: flux above the trough, from the particles), ciem_Sxx.png (Eq. 9 and 10), ciem_PressFiltered.png (3 sensors), each with
# its CSV; ciem_Figures.csv (figures.py: offshore H, H oscillation, L, plunging point, mass transport against the
# paper's numbers). Averages use the whole periods after T0.
DP ?= 0.1
TMAX ?= 24
ALPHA ?= 0.028
THREADS ?= 2
TOUT ?= 0.2
PERIOD ?= 6
T0 ?= 12
FCUT ?= 1
OUT ?= out_dp$(DP)
SPH ?= sph
PY ?= python
HERE := $(dir $(abspath $(lastword $(MAKEFILE_LIST))))

SMOKE_FILES = ciem_Elevation.csv ciem_ElevationNamed.csv ciem_Vel.csv ciem_Press.csv \
	ciem_WaveHeight.csv ciem_WaveHeight.png ciem_BedWaveHeight.csv ciem_BedWaveHeight.png \
	ciem_PhaseEta.csv ciem_PhaseEta.png ciem_VelProfiles.csv ciem_VelProfiles.png \
	ciem_MassTransport.csv ciem_MassTransport.png ciem_MassTransportPoints.csv ciem_Sxx.csv ciem_Sxx.png \
	ciem_PressFiltered.csv ciem_PressFiltered.png ciem_Figures.csv AWAS_mkbound1.csv

.PHONY: all case gencase run gauges measure analyse smoke clean

all: analyse

case: $(OUT)/CaseCIEM_Def.xml
$(OUT)/CaseCIEM_Def.xml: $(HERE)make_case.py
	$(PY) $(HERE)make_case.py --dp $(DP) --tmax $(TMAX) --tout $(TOUT) --alpha $(ALPHA) --out $@

gencase: $(OUT)/CaseCIEM.xml
$(OUT)/CaseCIEM.xml: $(OUT)/CaseCIEM_Def.xml
	$(SPH) gencase $< $(OUT)

run: $(OUT)/Run.done
$(OUT)/Run.done: $(OUT)/CaseCIEM.xml
	$(SPH) run $(OUT) --threads $(THREADS)
	touch $@

gauges: $(OUT)/ciem_Elevation.csv
$(OUT)/ciem_Elevation.csv: $(OUT)/Run.done
	$(PY) $(HERE)inrun2measure.py $(OUT)

measure: $(OUT)/ciem_Press.csv
$(OUT)/ciem_Press.csv: $(OUT)/Run.done
	$(SPH) measure $(OUT) --vars press --point 28.81,0,-2.40 --point 48.00,0,-0.78 --point 62.03,0,-0.78 \
		--savecsv $(OUT)/ciem

analyse: gauges measure
	$(SPH) analyse waveheight $(OUT)/ciem_Elevation.csv --t0 $(T0) -o $(OUT)/ciem_WaveHeight
	$(PY) $(HERE)plot_summary.py $(OUT)/ciem
	$(SPH) analyse phaseavg $(OUT)/ciem_ElevationNamed.csv -T $(PERIOD) --t0 $(T0) -o $(OUT)/ciem_PhaseEta
	$(SPH) analyse profiles $(OUT)/ciem_Vel.csv -T $(PERIOD) --t0 $(T0) --eta $(OUT)/ciem_Elevation.csv \
		-o $(OUT)/ciem_VelProfiles
	$(SPH) analyse masstransport $(OUT)/ciem_Vel.csv $(OUT)/ciem_Elevation.csv -T $(PERIOD) --t0 $(T0) \
		--bedz $(HERE)bed_xz.csv -o $(OUT)/ciem_MassTransportPoints
	$(SPH) analyse sxx $(OUT)/ciem_Vel.csv $(OUT)/ciem_Elevation.csv -T $(PERIOD) --t0 $(T0) \
		--bedz $(HERE)bed_xz.csv -o $(OUT)/ciem_Sxx
	$(SPH) analyse filter $(OUT)/ciem_Press.csv --fcut $(FCUT) -o $(OUT)/ciem_PressFiltered
	$(PY) $(HERE)figures.py $(OUT)/ciem --t0 $(T0) --period $(PERIOD)

# CI: the whole chain at dp 0.2 for 0.5 s. PERIOD=0.25 only so the averaging commands have whole "periods" to work on
# (the numbers are meaningless at this length; the target checks that every file appears and is not empty).
smoke:
	rm -rf smoke_out
	$(MAKE) -f $(HERE)Makefile DP=0.2 TMAX=0.5 TOUT=0.05 PERIOD=0.25 T0=0 FCUT=4 OUT=smoke_out all
	@for f in $(SMOKE_FILES); do test -s smoke_out/$$f || { echo "smoke: missing smoke_out/$$f"; exit 1; }; done
	@echo "smoke: all $(words $(SMOKE_FILES)) files present"

clean:
	rm -rf out_dp* smoke_out
