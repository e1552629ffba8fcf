#!/bin/sh
# Seed each fuzz target's corpus from the repository's own inputs (examples/, plans/, models/).
set -e
cd "$(dirname "$0")"
for t in scene task script plan obj stl urdf; do mkdir -p corpus/$t; done
cp ../examples/scenes/*.toml corpus/scene/
cp ../plans/*.toml corpus/task/
cp ../examples/scripts/*.toml corpus/script/
cp ../plans/*.plan.json corpus/plan/
cp ../models/*.obj corpus/obj/
cp ../models/*.stl corpus/stl/
cp ../models/*.urdf corpus/urdf/
