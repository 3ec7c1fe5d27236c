# SPDX-License-Identifier: Apache-2.0
# shellcheck shell=bash
# shellcheck disable=SC2154 # the variables named below are tools/with-vcan's
# tools/with-vcan's User-mode Linux path, sourced by it once the native path is
# out: checks that UML can run, writes the init script that sets up CAN and runs
# the command inside, boots UML and exits with the command's status (or 3 / 124).
# Uses what tools/with-vcan set: PROG UML_DEFAULT UML_MODULES_ROOT
# REQUIRED_MODULES SETUP_HINT, die and say, and ifaces extra_env mem mem_kb
# timeout_s verbose timing vcan_echo cmd native_why.

# ---------------------------------------------------------------- UML path: checks
uml=${WITH_VCAN_UML:-$UML_DEFAULT}
missing=()
uml_ok=1
if [[ ! -x $uml ]]; then
  missing+=("$uml not found (package user-mode-linux)")
  uml_ok=0
fi
find_tool() { PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin command -v "$1"; }
find_tool insmod >/dev/null || missing+=("insmod not found (package kmod)")
find_tool ip >/dev/null || missing+=("ip not found (package iproute2)")
kver=
if ((uml_ok)); then
  kver=$("$uml" --version 2>/dev/null | head -n1 | tr -d '[:space:]')
fi
if [[ -z $kver || ! -d $UML_MODULES_ROOT/$kver ]]; then
  # Fall back to the only (or newest) version directory.
  kver=$(ls -1 "$UML_MODULES_ROOT" 2>/dev/null | sort -V | tail -n1)
fi
moddir=$UML_MODULES_ROOT/$kver
if [[ -z $kver || ! -d $moddir ]]; then
  missing+=("no UML kernel modules under $UML_MODULES_ROOT (package user-mode-linux)")
else
  for m in "${REQUIRED_MODULES[@]}"; do
    [[ -f $moddir/kernel/$m ]] || missing+=("$moddir/kernel/$m not found")
  done
fi
if ((${#missing[@]})); then
  {
    if [[ -n $native_why ]]; then
      printf '%s: %s, and User-mode Linux cannot be used:\n' "$PROG" "$native_why"
    else
      printf '%s: User-mode Linux cannot be used:\n' "$PROG"
    fi
    printf '  - %s\n' "${missing[@]}"
    printf '%s: %s\n' "$PROG" "$SETUP_HINT"
  } >&2
  exit 2
fi

# ---------------------------------------------------------------- UML path: temp dir
# A short, private directory: it holds the init script, the status file, the output
# files and UML's uml_dir (pid file and mconsole socket, whose path must stay short).
tmp_base=${TMPDIR:-/tmp}
((${#tmp_base} <= 60)) && [[ -d $tmp_base && -w $tmp_base ]] || tmp_base=/tmp
W=$(mktemp -d "$tmp_base/with-vcan.XXXXXX") || die 3 "cannot create a temporary directory in $tmp_base"
W=$(cd "$W" && pwd -P)
chmod 700 "$W"
umid=wv-$$-${W##*.}

uml_pid=
tail_pids=()
watchdog_pid=

# Running and not a zombie (kill -0 succeeds on an unreaped child).
alive() {
  local st
  read -r _ _ st _ 2>/dev/null <"/proc/$1/stat" || return 1
  [[ $st != Z ]]
}

kill_uml() {
  [[ -n $uml_pid ]] || return 0
  if alive "$uml_pid"; then
    # SIGTERM to UML's main process only: it then kills its helpers and exits.
    # (Signals sent to its ptraced helper processes make it hang instead.)
    kill -TERM "$uml_pid" 2>/dev/null
    local n
    for ((n = 0; n < 30; n++)); do
      alive "$uml_pid" || break
      sleep 0.1
    done
  fi
  # UML's helper processes share its process group (setsid below): none may survive.
  kill -KILL -- "-$uml_pid" 2>/dev/null
  wait "$uml_pid" 2>/dev/null
  uml_pid=
}

cleanup() {
  trap - EXIT INT TERM HUP
  kill_uml
  [[ -n $watchdog_pid ]] && kill "$watchdog_pid" 2>/dev/null
  local p
  for p in "${tail_pids[@]}"; do kill "$p" 2>/dev/null; done
  if [[ -n ${WITH_VCAN_KEEP:-} && -n ${W:-} ]]; then
    printf '%s: kept %s\n' "$PROG" "$W" >&2
  elif [[ -n ${W:-} && -d $W ]]; then
    rm -rf -- "$W"
  fi
}
on_signal() {
  local sig=$1 code=$2
  printf '%s: %s received, stopping UML\n' "$PROG" "$sig" >&2
  cleanup
  exit "$code"
}
trap cleanup EXIT
trap 'on_signal SIGINT 130' INT
trap 'on_signal SIGTERM 143' TERM
trap 'on_signal SIGHUP 129' HUP

# ---------------------------------------------------------------- UML path: init script
q() { printf '%q' "$1"; }

# modprobe for the UML kernel (autoload of can-bcm, can-gw, can-j1939, ... on demand):
# kmod looks in <root>/lib/modules/<version>; point a private root at the UML modules.
mkdir -p "$W/modroot/lib/modules"
ln -s "$moddir" "$W/modroot/lib/modules/$kver"
cat >"$W/modprobe" <<EOF
#!/bin/sh
exec $(q "$(find_tool modprobe || echo /sbin/modprobe)") -d $(q "$W/modroot") "\$@"
EOF
chmod +x "$W/modprobe"

env_lines=()
add_env() { env_lines+=("export $1=$(q "$2")"); }
while IFS= read -r name; do
  case $name in
    HOME | USER | LOGNAME | PATH | SHELL | TERM | TZ | TMPDIR | LANG | LANGUAGE | LC_* | \
      LD_LIBRARY_PATH | *SAN_OPTIONS | MRM_* | GTEST_* | CTEST_*) add_env "$name" "${!name}" ;;
  esac
done < <(compgen -e)
for name in "${extra_env[@]}"; do
  [[ -n ${!name+set} ]] && add_env "$name" "${!name}"
done
[[ -n ${PATH:-} ]] || add_env PATH /usr/local/bin:/usr/bin:/bin

run_as=()
if ((EUID != 0)); then
  groups=$(id -G | tr ' ' ,)
  run_as=("$(find_tool setpriv || echo setpriv)" "--reuid=$EUID" "--regid=$(id -g)" "--groups=$groups" --)
fi

ulimit_lines=()
for o in n l r s c; do
  h=$(ulimit -H -$o 2>/dev/null) && s=$(ulimit -S -$o 2>/dev/null) || continue
  ulimit_lines+=("ulimit -H -$o $h 2>/dev/null; ulimit -S -$o $s 2>/dev/null")
done

mods=()
for m in "${REQUIRED_MODULES[@]}"; do mods+=("$moddir/kernel/$m"); done

cwd=$(pwd -P)
# Mounts inside UML (they hide the host's directories from UML only, never on the
# host). One `mount -a` is much faster than one mount process each. A private
# tmpfs is skipped where our directory or the working directory lives.
under() { case "$2/" in "$1"/*) return 0 ;; esac; return 1; }
{
  echo "proc /proc proc defaults 0 0"
  echo "sysfs /sys sysfs defaults 0 0"
  echo "devpts /dev/pts devpts gid=5,mode=620,ptmxmode=666,X-mount.mkdir 0 0"
  for d in /dev/shm /run; do
    under "$d" "$W" || under "$d" "$cwd" || [[ ! -d $d ]] ||
      echo "tmpfs $d tmpfs mode=$([[ $d == /run ]] && echo 755 || echo 1777),nosuid,nodev,X-mount.mkdir 0 0"
  done
} >"$W/fstab"
{
  echo "link set up dev lo"
  for i in "${ifaces[@]}"; do
    echo "link add dev $i type vcan"
    echo "link set up dev $i"
  done
} >"$W/ip.batch"
# One modprobe process (each costs time in UML); two with --vcan-echo, which
# passes vcan its parameter.
vcan_param=
load_mods='"$W/modprobe" -a can-raw vcan'
if ((vcan_echo)); then
  vcan_param=' echo=1'
  load_mods='{ "$W/modprobe" -a can-raw && "$W/modprobe" vcan echo=1; }'
fi
{
  cat <<EOF
#!/bin/bash
# Generated by tools/with-vcan; runs as PID 1 inside User-mode Linux.
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
W=$(q "$W")
CWD=$(q "$cwd")
echo "\$EPOCHREALTIME" >"\$W/t_init"
off() { poweroff -f 2>/dev/null || halt -f 2>/dev/null || echo o >/proc/sysrq-trigger; sleep 10; }
fail() { echo "\$*" >"\$W/setup_error"; echo "with-vcan(init): \$*"; off; }
mount -a -T "\$W/fstab" || fail "mounting proc, sysfs, devpts, tmpfs failed (\$W/fstab)"
echo "\$W/modprobe" >/proc/sys/kernel/modprobe
if ! $load_mods; then
  echo "with-vcan(init): modprobe failed, trying insmod"
EOF
  for m in "${mods[@]}"; do
    b=${m##*/}
    b=${b%.ko}
    p=
    [[ $b == vcan ]] && p=$vcan_param
    printf '  [ -d /sys/module/%s ] || insmod %q%s || fail "insmod %q failed"\n' "${b//-/_}" "$m" "$p" "$m"
  done
  cat <<EOF
fi
ip -batch "\$W/ip.batch" || fail "cannot bring up lo / create ${ifaces[*]} (ip -batch \$W/ip.batch)"
echo $(q "$(cat /proc/sys/kernel/hostname 2>/dev/null || echo with-vcan)") >/proc/sys/kernel/hostname
EOF
  printf '%s\n' "${ulimit_lines[@]}"
  printf 'umask %s\n' "$(umask)"
  echo 'cd "$CWD" || fail "cannot cd to $CWD inside UML"'
  printf 'cmd=(%s)\n' "$(printf '%q ' "${run_as[@]}" "${cmd[@]}")"
  echo 'echo "$EPOCHREALTIME" >"$W/t_cmd"'
  echo '('
  echo '  for v in $(compgen -e); do unset "$v"; done'
  printf '  %s\n' "${env_lines[@]}"
  echo '  exec "${cmd[@]}"'
  echo ') </dev/null >>"$W/stdout" 2>>"$W/stderr"'
  cat <<'EOF'
rc=$?
echo "$rc" >"$W/status.tmp" && mv -f "$W/status.tmp" "$W/status"
off
EOF
} >"$W/init"
chmod 755 "$W/init"
: >"$W/stdout"
: >"$W/stderr"
: >"$W/boot.log"

# UML keeps its "physical" memory in a file under $TMPDIR or /dev/shm; a small
# /dev/shm (containers: 64M) would make it crash, so fall back to our directory.
uml_env=()
if [[ -z ${TMPDIR:-}${TMP:-}${TEMP:-} ]]; then
  shm_kb=$(df -Pk /dev/shm 2>/dev/null | awk 'NR==2 {print $4}')
  if [[ -z $shm_kb ]] || ((shm_kb < mem_kb)); then
    uml_env=(TMPDIR="$W")
    say "/dev/shm has ${shm_kb:-no} KB free (< $mem): UML memory file in $W"
  fi
fi

# ---------------------------------------------------------------- UML path: boot
# shellcheck disable=SC2054 # the commas belong to UML options
kargs=(
  "mem=$mem" root=/dev/root rootfstype=hostfs rootflags=/ rw "init=$W/init"
  con=null ssl=null con0=null,fd:1 "umid=$umid" "uml_dir=$W"
  pty.legacy_count=0 # the legacy-pty setup costs 0.6 s of boot
)
say "booting UML: $uml ${kargs[*]}"
t0=$(date +%s.%N)
(
  cd "$W" || exit 1
  ulimit -c 0
  exec env "${uml_env[@]}" setsid "$uml" "${kargs[@]}" </dev/null >>"$W/boot.log" 2>&1
) &
uml_pid=$!

# Pass the command's output through while it runs (tail exits once UML is gone
# and the file is drained).
tail -c +1 -s 0.1 -f --pid="$uml_pid" "$W/stdout" &
tail_pids+=($!)
tail -c +1 -s 0.1 -f --pid="$uml_pid" "$W/stderr" >&2 &
tail_pids+=($!)
if ((verbose)); then
  tail -c +1 -s 0.1 -f --pid="$uml_pid" "$W/boot.log" >&2 &
  tail_pids+=($!)
fi

if [[ -n $timeout_s ]]; then
  (
    trap 'kill "$sp" 2>/dev/null; exit 0' TERM
    sleep "$timeout_s" &
    sp=$!
    wait "$sp"
    : >"$W/timed_out"
    kill -TERM "$uml_pid" 2>/dev/null
    sleep 3 &
    sp=$!
    wait "$sp"
    kill -KILL -- "-$uml_pid" 2>/dev/null
  ) &
  watchdog_pid=$!
fi

wait "$uml_pid"
uml_rc=$?
uml_pid=
t_end=$(date +%s.%N)
[[ -n $watchdog_pid ]] && { kill "$watchdog_pid" 2>/dev/null; wait "$watchdog_pid" 2>/dev/null; watchdog_pid=; }
for p in "${tail_pids[@]}"; do wait "$p" 2>/dev/null; done
tail_pids=()

if [[ -f $W/t_cmd ]] && ((timing || verbose)); then
  awk -v a="$t0" -v b="$(cat "$W/t_cmd")" -v c="$t_end" -v p="$PROG" \
    'BEGIN { printf "%s: UML boot-to-command %.2f s, total %.2f s\n", p, b - a, c - a }' >&2
fi

if [[ -f $W/timed_out ]]; then
  printf '%s: timed out after %s s; UML killed\n' "$PROG" "$timeout_s" >&2
  exit 124
fi
if [[ -f $W/status ]]; then
  rc=$(<"$W/status")
  [[ $rc =~ ^[0-9]+$ ]] || rc=3
  exit "$rc"
fi
{
  if [[ -f $W/setup_error ]]; then
    printf '%s: CAN setup inside UML failed: %s\n' "$PROG" "$(<"$W/setup_error")"
  else
    printf '%s: User-mode Linux (%s) stopped (exit %s) before the command finished\n' "$PROG" "$uml" "$uml_rc"
  fi
  if ((!verbose)); then
    printf '%s: last lines of the UML boot log:\n' "$PROG"
    if [[ -s $W/boot.log ]]; then tail -n 15 "$W/boot.log" | sed 's/^/  | /'; else echo '  | (empty)'; fi
  fi
} >&2
exit 3
