#!/usr/bin/env bash
# Fetches real robot descriptions as their ROS packages ship them (URDF, SRDF, STL and COLLADA
# meshes with package:// URIs) from the PyPI package example-robot-data (Gepetto, LAAS-CNRS;
# BSD-3; each robot under its own upstream licence), and unpacks the arms nac-sim is tested on:
# Universal Robots UR5, Franka Emika Panda, UFACTORY xArm7, Kinova Jaco2 (j2s6s200), Unitree Z1,
# the SO-100 and SO-101 hobby arms, PAL Talos' left arm, the human-body model, PAL Tiago, and
# three full robots whose files need a reader as lenient as urdfdom: Willow Garage's PR2, IIT's
# Centauro and IIT's iCub.
#
#   scripts/fetch-robot-data.sh DIR
#
# leaves DIR/example-robot-data/robots/<robot>; point nac-sim at it with
#   --package-path example-robot-data=DIR/example-robot-data
# Nothing is fetched if DIR already holds them.
set -euo pipefail
VERSION=6.0.0
SET=4
dir=${1:?usage: fetch-robot-data.sh DIR}
share="$dir/example-robot-data"
robots="ur_description panda_description xarm_description kinova_description z1_description so_arm_description talos_data human_description tiago_description pr2_description centauro_description icub_description"
if [ -f "$share/.complete-$VERSION-$SET" ]; then
  echo "$share"
  exit 0
fi
mkdir -p "$dir"
wheels=$(mktemp -d)
trap 'rm -rf "$wheels"' EXIT
python3 -m pip download --quiet --disable-pip-version-check --no-deps \
  "example-robot-data==$VERSION" -d "$wheels" >&2
python3 - "$wheels" "$share" $robots <<'PY'
import pathlib, sys, zipfile
wheels, share, robots = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), sys.argv[3:]
wheel = next(wheels.glob("example_robot_data-*.whl"))
prefix = "cmeel.prefix/share/example-robot-data/"
with zipfile.ZipFile(wheel) as z:
    for name in z.namelist():
        if not name.startswith(prefix) or name.endswith("/"):
            continue
        rest = name[len(prefix):]
        parts = rest.split("/")
        if rest == "package.xml" or (len(parts) > 2 and parts[0] == "robots" and parts[1] in robots):
            target = share / rest
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(z.read(name))
PY
touch "$share/.complete-$VERSION-$SET"
echo "$share"
