#!/usr/bin/env bash
# Fetches a corpus of public robot descriptions, as their PyPI packages ship them (URDF files
# with their meshes), for the urdfdom comparison of tests/it/urdf_corpus.rs:
#
#   example-robot-data 6.0.0  (Gepetto, LAAS-CNRS; BSD-3)   share/example-robot-data
#   pybullet 3.2.7            (Bullet Physics; zlib)         pybullet_data
#   icub-models 3.2.0         (IIT; CC-BY-SA-4.0)            share/iCub
#   rtb-data 2.0.0            (Peter Corke's Robotics Toolbox; MIT) rtbdata/xacro (the .urdf files)
#
#   scripts/fetch-urdf-corpus.sh DIR
#
# leaves DIR/<package>/… and prints DIR. Nothing is fetched if DIR already holds them.
set -euo pipefail
SET=1
dir=${1:?usage: fetch-urdf-corpus.sh DIR}
if [ -f "$dir/.complete-$SET" ]; then
  echo "$dir"
  exit 0
fi
mkdir -p "$dir"
wheels=$(mktemp -d)
trap 'rm -rf "$wheels"' EXIT
python3 -m pip download --quiet --disable-pip-version-check --no-deps -d "$wheels" \
  example-robot-data==6.0.0 pybullet==3.2.7 icub-models==3.2.0 rtb-data==2.0.0 >&2
python3 - "$wheels" "$dir" <<'PY'
import pathlib, sys, zipfile
wheels, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
# (wheel prefix, prefix inside it, folder under DIR)
layout = [
    ("example_robot_data-", "cmeel.prefix/share/example-robot-data/", "example-robot-data"),
    ("pybullet-", "pybullet_data/", "pybullet_data"),
    ("icub_models-", "icub_models-3.2.0.data/data/share/iCub/", "iCub"),
    ("rtb_data-", "rtbdata/xacro/", "rtb-data"),
]
# Only what a URDF reads: the descriptions and their meshes (not textures, videos or SDF worlds).
kept = (".urdf", ".stl", ".obj", ".dae", ".mtl", ".xml", ".srdf")
for start, prefix, folder in layout:
    wheel = next(w for w in wheels.iterdir() if w.name.startswith(start))
    with zipfile.ZipFile(wheel) as z:
        for name in z.namelist():
            if name.startswith(prefix) and name.lower().endswith(kept):
                target = out / folder / name[len(prefix):]
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes(z.read(name))
PY
touch "$dir/.complete-$SET"
echo "$dir"
