# Source this file (bash) to use the Sixton stack in the current shell:
#   source scripts/env.sh
# It activates the project venv (the ROS 2 Jazzy prefix) and the built ros_ws overlay.
_sixton_repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
_sixton_venv=${SIXTON_VENV:-$_sixton_repo/.venv}
if [ ! -f "$_sixton_repo/ros_ws/install/local_setup.bash" ] || [ ! -x "$_sixton_venv/bin/python" ]; then
  echo "[env] the stack is not set up yet: run scripts/setup.sh first" >&2
  return 1 2>/dev/null || exit 1
fi
# shellcheck disable=SC1091
. "$_sixton_venv/bin/activate"
export AMENT_PREFIX_PATH="$_sixton_venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}"
export RMW_IMPLEMENTATION=${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}
# Talk on this host only unless the user asks otherwise (README, "Exposure"): a Fast DDS profile
# whose only transports are loopback UDP and shared memory. Measured with these wheels:
# ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST alone still opens sockets on every interface (and, with
# the profile, adds two on eth0), while the profile with the system's default range binds
# 127.0.0.1 only. Fast DDS 2.x reads FASTRTPS_DEFAULT_PROFILES_FILE (3.x: FASTDDS_...).
# SIXTON_NETWORK=any leaves the host on purpose (e.g. simulator and controller on two machines).
if [ "${SIXTON_NETWORK:-localhost}" = any ]; then
  export ROS_AUTOMATIC_DISCOVERY_RANGE=${ROS_AUTOMATIC_DISCOVERY_RANGE:-SUBNET}
  export FASTRTPS_DEFAULT_PROFILES_FILE=$_sixton_repo/scripts/fastdds_network.xml  # UDP, fast repair: says why
  export FASTDDS_DEFAULT_PROFILES_FILE=$FASTRTPS_DEFAULT_PROFILES_FILE
else
  export ROS_AUTOMATIC_DISCOVERY_RANGE=SYSTEM_DEFAULT
  export FASTRTPS_DEFAULT_PROFILES_FILE=$_sixton_repo/scripts/fastdds_localhost.xml
  export FASTDDS_DEFAULT_PROFILES_FILE=$FASTRTPS_DEFAULT_PROFILES_FILE
fi
# colcon's generated scripts read unset variables: relax nounset while sourcing them.
_sixton_nounset=$(set -o | awk '$1=="nounset"{print $2}')
set +u
# shellcheck disable=SC1091
. "$_sixton_repo/ros_ws/install/local_setup.bash"
[ "$_sixton_nounset" = on ] && set -u
# the benchmarks' package (bench/sixton_bench: python -m sixton_bench, scripts/bench_*.py)
export PYTHONPATH="$_sixton_repo/bench${PYTHONPATH:+:$PYTHONPATH}"
unset _sixton_repo _sixton_venv _sixton_nounset
