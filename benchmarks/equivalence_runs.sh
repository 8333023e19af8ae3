#!/usr/bin/env bash
# The equivalence runs of a code tree, for benchmarks/compare_runs.py (is a refactor behaviour-preserving?):
#   bash benchmarks/equivalence_runs.sh CODE_ROOT OUT_ROOT      (e.g. a frozen `git worktree` of the old code)
# dam break dp 0.02 to 0.5 s (Verlet, DBC), the same with symplectic + laminar+SPS to 0.2 s, and the CIEM smoke run
# (dp 0.2, 3 s: mDBC, symplectic, piston order 2 + AWAS, in-run gauges).
set -euo pipefail
CODE=$1; OUT=$2
export PYTHONPATH=$CODE
SPH="python -m sphcli.cli"
mkdir -p $OUT
sed 's/dp="0.01"/dp="0.02"/' $CODE/cases/dambreak2d/CaseDambreak2D_Def.xml > $OUT/CaseDB_Def.xml
(cd $OUT && $SPH gencase CaseDB_Def.xml db > /dev/null && $SPH run db --tmax 0.5 --tout 0.1 --threads 2 --quiet)
sed -e 's/key="ViscoTreatment" value="1"/key="ViscoTreatment" value="2"/' -e 's/key="Visco" value="0.02"/key="Visco" value="1e-6"/' $OUT/CaseDB_Def.xml > $OUT/CaseDBSPS_Def.xml
(cd $OUT && $SPH gencase CaseDBSPS_Def.xml dbsps > /dev/null && $SPH run dbsps --tmax 0.2 --tout 0.1 --threads 2 --quiet --symplectic)
(cd $OUT && python $CODE/cases/ciem_flume/make_case.py --dp 0.2 --tmax 3 --tout 0.1 --alpha 0.028 --out ciem/CaseCIEM_Def.xml > /dev/null && $SPH gencase ciem/CaseCIEM_Def.xml ciem > /dev/null && $SPH run ciem --threads 2 --quiet)
echo "equivalence runs in $OUT"
