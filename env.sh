#!/usr/bin/env bash
# pneuservo environment: source it (`. ./env.sh`) or use it as a wrapper (`./env.sh CMD ARGS...`).
#
# It is the single place that says how every process of this project runs:
#  * DDS stays on this machine: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST is forced, whatever the shell had.
#  * ROS_DOMAIN_ID: kept if the caller set one (tests set a unique one per test), else PNEUSERVO_DOMAIN_ID or 42.
#  * the colcon install/ of the three packages and the .venv (ROS wheels) are on AMENT_PREFIX_PATH,
#    PYTHONPATH and PATH; ROS_HOME and ROS_LOG_DIR live under the ignored build/ folder.
#  * LD_LIBRARY_PATH is what the ros-wheels bootstrapper would compute, set once here so that
#    Python does not re-exec itself at every start-up.
_ps_root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
_ps_venv="${PNEUSERVO_VENV:-$_ps_root/.venv}"
# the venv's Python version (3.11 for the PyPI wheels; 3.12 in a --system-site-packages venv on a real Jazzy)
_ps_pyver="$(ls -d "$_ps_venv"/lib/python3.* 2>/dev/null | head -n 1 | sed 's|.*/python||')"
_ps_pyver="${_ps_pyver:-3.11}"
_ps_site="$_ps_venv/lib/python$_ps_pyver/site-packages"

export PNEUSERVO_ROOT="$_ps_root"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-${PNEUSERVO_DOMAIN_ID:-42}}"
export RMW_IMPLEMENTATION=rmw_fastrtps_cpp
# discovery timing only (see the file); Fast DDS 2.x reads the first name, 3.x the second
export FASTRTPS_DEFAULT_PROFILES_FILE="$_ps_root/config/fastdds.xml"
export FASTDDS_DEFAULT_PROFILES_FILE="$_ps_root/config/fastdds.xml"
export ROS_HOME="$_ps_root/build/ros_home"
export ROS_LOG_DIR="$_ps_root/build/ros_log"
# numba caches its kernels beside the installed modules (install/*/.../__pycache__), the same
# place with or without this file: NUMBA_CACHE_DIR is left as the caller has it.
export MPLBACKEND=Agg
export PYTHONUNBUFFERED=1

_ps_ament="" _ps_py="" _ps_bin=""
for _ps_pkg in pneuservo_ros pneuservo_design pneuservo_sim; do
  _ps_ament="$_ps_ament:$_ps_root/install/$_ps_pkg"
  _ps_py="$_ps_py:$_ps_root/install/$_ps_pkg/lib/python$_ps_pyver/site-packages"
  _ps_bin="$_ps_bin:$_ps_root/install/$_ps_pkg/lib/$_ps_pkg"
done
# in front of what the shell has (a sourced /opt/ros/jazzy/setup.bash keeps its paths behind ours)
export AMENT_PREFIX_PATH="${_ps_ament#:}:$_ps_venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export PYTHONPATH="${_ps_py#:}${PYTHONPATH:+:$PYTHONPATH}"
export PATH="$_ps_venv/bin${_ps_bin}:$PATH"

_ps_ld="$_ps_venv/lib"
for _ps_lib in "$_ps_site"/ros_*.libs; do
  [ -d "$_ps_lib" ] && _ps_ld="$_ps_ld:$_ps_lib"
done
export LD_LIBRARY_PATH="$_ps_ld${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export _ROS_WHEELS_BOOTSTRAP_COMPLETE=1
mkdir -p "$ROS_HOME" "$ROS_LOG_DIR" 2>/dev/null
unset _ps_root _ps_venv _ps_pyver _ps_site _ps_ament _ps_py _ps_bin _ps_pkg _ps_ld _ps_lib

# Used as a wrapper: run the command in this environment.
if [ "${BASH_SOURCE[0]}" = "$0" ] && [ $# -gt 0 ]; then
  exec "$@"
fi
