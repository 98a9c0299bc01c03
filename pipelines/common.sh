# shellcheck shell=bash
# SPDX-License-Identifier: LGPL-2.1-or-later
# Copyright (C) 2026 gst-mcvolume developers
#
# What the pipeline scripts share; each of them sources this file (it is not
# run on its own), after its `set` line:
#
#   source "$(dirname -- "$(readlink -f -- "${BASH_SOURCE[0]}")")/common.sh"
#
# - Usage: --help prints the script's header comment, the comment block
#   from the line after the shebang to the first line that is not a comment
#   (without the licence lines), so the help is the documentation at the top
#   of the script and cannot drift from it. Options are listed there.
# - Options: a script declares its options (mcv_option, mcv_flag, and
#   mcv_shared_options for those several scripts take, with one default),
#   then calls mcv_parse_options "$@"; the operands are left in
#   mcv_operands.
# - The sample rig: found relative to the script's own resolved location,
#   so the source tree, an installed prefix, a staged install (DESTDIR) and
#   a prefix moved elsewhere all work: calibration/rig beside pipelines/ in
#   the source tree, rig/ beside pipelines/ in share/gst-mcvolume when
#   installed (pipelines/meson.build and calibration/meson.build install
#   both there).
# - mcv_camera_branch: camera N's branch into mcvolume (named mcv), with the
#   segmentation the script's options ask for.
# - The launch line: a path goes in through mcv_q, so that spaces in it
#   stay inside its value; mcv_exec_launch prints the command and runs it
#   (mcv_launch_words splits the line into gst-launch-1.0's arguments).

# The script that sourced this file, its links resolved.
mcv_script="$(readlink -f -- "${BASH_SOURCE[1]}")"
mcv_name="${mcv_script##*/}"
mcv_dir="${mcv_script%/*}"
# The variables the pieces below read where a script has the option; never
# taken from the environment.
unset -v masks segment_props backgrounds learn output

# mcv_usage: the script's header comment, without the comment marks.
mcv_usage() {
  awk 'NR == 1 { next }
       !/^#/ { exit }
       /^# (SPDX-License-Identifier|Copyright)/ { licence = 1; next }
       licence && /^#$/ { licence = 0; next }
       { licence = 0; sub(/^# ?/, ""); print }' "$mcv_script"
}

# mcv_usage_error: "usage:" and the script's command lines from its header
# (the lines from the first "  pipelines/NAME" to the next empty one) on
# stderr, then where to read more; exits 2.
mcv_usage_error() {
  {
    echo "usage:"
    mcv_usage | awk -v cmd="  pipelines/$mcv_name" 'index($0, cmd) == 1 { on = 1 } on && $0 == "" { exit } on'
    echo "($mcv_name --help tells more)"
  } >&2
  exit 2
}

# mcv_die STATUS MESSAGE: prints "NAME: MESSAGE" on stderr and exits with
# STATUS (2: the command line is wrong, 1: anything else).
mcv_die() {
  local status="$1"
  shift
  echo "$mcv_name: $*" >&2
  exit "$status"
}

# mcv_need_file WHAT PATH: exits with "WHAT 'PATH' not found" unless PATH is
# a file.
mcv_need_file() {
  [ -f "$2" ] || mcv_die 1 "$1 '$2' not found"
}

# mcv_need_gst_launch: exits, naming the package, unless gst-launch-1.0 is
# on PATH.
mcv_need_gst_launch() {
  command -v gst-launch-1.0 >/dev/null || mcv_die 1 "gst-launch-1.0 not found (install gstreamer1.0-tools)"
}

# --- Options ---------------------------------------------------------------

declare -A mcv_option_var=() mcv_flag_value=()
mcv_operands=()
# Set to 1 to print the usage on stderr after an unknown argument.
mcv_usage_on_error=0

# mcv_option --NAME VAR [DEFAULT]: --NAME VALUE sets VAR to VALUE; VAR
# starts as DEFAULT ("" when not given).
mcv_option() {
  mcv_option_var[$1]="$2"
  printf -v "$2" '%s' "${3-}"
}

# mcv_flag --NAME VAR VALUE DEFAULT: --NAME sets VAR to VALUE; VAR starts as
# DEFAULT.
mcv_flag() {
  mcv_option_var[$1]="$2"
  mcv_flag_value[$1]="$3"
  printf -v "$2" '%s' "$4"
}

# mcv_shared_options --NAME...: the options several scripts take, each with
# its one variable and default.
mcv_shared_options() {
  local mcv__name
  for mcv__name; do
    case "$mcv__name" in
      --points) mcv_option --points points 100000 ;;
      --seed) mcv_option --seed seed 0 ;;
      --measure) mcv_option --measure measure_props ;;
      --segment) mcv_option --segment segment_props ;;
      --backgrounds) mcv_option --backgrounds backgrounds ;;
      --masks) mcv_flag --masks masks 1 0 ;;
      --caps) mcv_option --caps caps "image/jpeg,width=1280,height=720,framerate=30/1" ;;
      --output) mcv_option --output output ;;
      *) echo "common.sh: no shared option $mcv__name" >&2; exit 70 ;;
    esac
  done
}

# mcv_parse_options [--no-operands | --operands MIN] ARG...: sets the
# variables of the options among ARG. Options come first; the first argument
# that is not one (or what follows "--") starts the operands, left in the
# array mcv_operands. -h or --help prints the usage and exits 0; an unknown
# option, an option without its value, fewer than MIN operands
# (mcv_usage_error) or, with --no-operands, any operand exits 2.
mcv_parse_options() {
  local mcv__operands=1 mcv__min=0
  if [ "${1-}" = --no-operands ]; then
    mcv__operands=0
    shift
  elif [ "${1-}" = --operands ]; then
    mcv__min="$2"
    shift 2
  fi
  while [ $# -gt 0 ]; do
    case "$1" in
      -h|--help) mcv_usage; exit 0 ;;
      --)
        [ "$mcv__operands" -eq 1 ] || mcv__unknown "unknown argument" "$1"
        shift
        break ;;
      -*)
        if [ -n "${mcv_option_var[$1]+set}" ]; then
          if [ -n "${mcv_flag_value[$1]+set}" ]; then
            printf -v "${mcv_option_var[$1]}" '%s' "${mcv_flag_value[$1]}"
            shift
          else
            [ $# -ge 2 ] || mcv_die 2 "$1 needs a value"
            printf -v "${mcv_option_var[$1]}" '%s' "$2"
            shift 2
          fi
        elif [ "$mcv__operands" -eq 1 ]; then
          mcv__unknown "unknown option" "$1"
        else
          mcv__unknown "unknown argument" "$1"
        fi ;;
      *)
        [ "$mcv__operands" -eq 1 ] || mcv__unknown "unknown argument" "$1"
        break ;;
    esac
  done
  [ $# -ge "$mcv__min" ] || mcv_usage_error
  # shellcheck disable=SC2034  # the scripts read it
  mcv_operands=("$@")
}

mcv__unknown() {
  echo "$mcv_name: $1 '$2'" >&2
  if [ "$mcv_usage_on_error" -eq 1 ]; then mcv_usage >&2; fi
  exit 2
}

# --- The rig ---------------------------------------------------------------

# mcv_sample_rig: the path of the sample rig's default-rig.yml beside this
# script (calibration/rig in the source tree, rig/ when installed), or
# nothing when there is none.
mcv_sample_rig() {
  local top
  top="$(cd "$mcv_dir/.." && pwd)"
  local candidate
  for candidate in "$top/calibration/rig/default-rig.yml" "$top/rig/default-rig.yml"; do
    if [ -f "$candidate" ]; then
      echo "$candidate"
      return
    fi
  done
}

# mcv_rig_or_sample: keeps the rig file given (--rig, in the variable rig),
# or takes the sample rig when none was; exits unless the file is there.
mcv_rig_or_sample() {
  if [ -z "$rig" ]; then
    rig="$(mcv_sample_rig)"
    [ -n "$rig" ] || mcv_die 1 "no sample rig beside $mcv_dir (../calibration/rig or ../rig; give --rig FILE)"
  fi
  mcv_need_file "rig file" "$rig"
}

# --- Pipeline pieces -------------------------------------------------------

# mcv_q VALUE: VALUE as one word of a launch line, so that a path with
# spaces stays one property value: its spaces and tabs are held as \x1f
# until mcv_launch_words splits the line.
mcv_q() {
  local v="${1// /$'\x1f'}"
  printf '%s' "${v//$'\t'/$'\x1f'}"
}

# mcv_launch_words [LINE]: the words of LINE (default: the variable launch)
# in the array mcv_words, for gst-launch-1.0 "${mcv_words[@]}": split at
# spaces, a value given through mcv_q one word with its spaces (gst-launch
# keeps each argument whole), no word globbed.
mcv_launch_words() {
  local line="${1-$launch}" w
  local -a split
  read -r -a split <<< "$line"
  mcv_words=()
  for w in "${split[@]}"; do mcv_words+=("${w//$'\x1f'/ }"); done
}

# mcv_show_launch [LINE]: the launch line as a shell command would give it
# (a quoted value's spaces escaped), for the line the scripts print.
mcv_show_launch() {
  local line="${1-$launch}"
  printf '%s' "${line//$'\x1f'/\\ }"
}

# mcv_records_sink: where the JSON records go: --output FILE, or stdout.
mcv_records_sink() {
  if [ -n "${output:-}" ]; then echo "filesink location=$(mcv_q "$output")"; else echo "fdsink fd=1"; fi
}

# mcv_num_buffers FRAMES: "num-buffers=FRAMES", or nothing for FRAMES < 0
# (until the source ends).
mcv_num_buffers() {
  if [ "$1" -ge 0 ]; then echo "num-buffers=$1"; fi
}

# mcv_decoder CAPS: what turns a camera's CAPS into raw video.
mcv_decoder() {
  case "$1" in
    image/jpeg*) echo "jpegdec ! videoconvert" ;;
    *) echo "videoconvert" ;;
  esac
}

# mcv_camera_branch N SOURCE [BEFORE_MCV]: appends camera N's branch to the
# variable launch:
#
#   SOURCE ! SEGMENTATION [! BEFORE_MCV] ! mcv.sink_N
#
# SOURCE ends in raw video; BEFORE_MCV (a queue, imagefreeze) goes between
# the segmentation and mcvolume, whose pad sink_N is the rig's camera_N.
# SEGMENTATION is what the script's options ask for: with --masks the
# frames are masks already (GRAY8 caps); otherwise silhouettesegment, with
# the --segment properties (where the script has --segment), camera N's
# image of --backgrounds, and --learn-background N (variable learn).
mcv_camera_branch() {
  local n="$1" source="$2" before_mcv="${3-}" segmentation
  if [ "${masks:-0}" -eq 1 ]; then
    segmentation="video/x-raw,format=GRAY8"
  else
    segmentation="silhouettesegment${segment_props+ $segment_props}"
    local background_images
    IFS=',' read -r -a background_images <<< "${backgrounds:-}"
    local background="${background_images[$n]:-}"
    if [ -n "$background" ]; then
      mcv_need_file "background" "$background"
      segmentation+=" background=$(mcv_q "$background")"
    fi
    if [ "${learn:-0}" -gt 0 ]; then segmentation+=" learn-background=$learn"; fi
  fi
  launch+=" $source ! $segmentation${before_mcv:+ ! $before_mcv} ! mcv.sink_$n"
}

# mcv_exec_launch FLAG...: prints the gst-launch-1.0 command (FLAGs, then
# the variable launch) on stderr, then runs it in place of the script.
mcv_exec_launch() {
  echo "gst-launch-1.0 $* $(mcv_show_launch)" >&2
  mcv_launch_words
  exec gst-launch-1.0 "$@" "${mcv_words[@]}"
}

# mcv_run_launch FLAG...: like mcv_exec_launch, but gst-launch-1.0 runs as
# a child in a session of its own, so that the script can do more when it
# ends; SIGINT and SIGTERM to the script are passed on to it once (Ctrl-C
# at a terminal reaches the script only, and gst-launch -e turns it into
# end-of-stream). Returns gst-launch's exit status.
mcv_run_launch() {
  echo "gst-launch-1.0 $* $(mcv_show_launch)" >&2
  mcv_launch_words
  local mcv__pid mcv__status
  trap 'kill -INT "$mcv__pid" 2>/dev/null' INT
  trap 'kill -TERM "$mcv__pid" 2>/dev/null' TERM
  setsid gst-launch-1.0 "$@" "${mcv_words[@]}" &
  mcv__pid=$!
  # wait returns early (status > 128) when a trapped signal arrives; wait
  # again until gst-launch has really ended.
  while :; do
    mcv__status=0
    wait "$mcv__pid" || mcv__status=$?
    kill -0 "$mcv__pid" 2>/dev/null || break
  done
  trap - INT TERM
  return "$mcv__status"
}

# --- Settings in a recording -----------------------------------------------
#
# record.sh writes what a replay needs into the Matroska file: global tags
# MCV_<NAME> (the names in mcv_setting_names) and the rig file as an
# attachment. mkvpropedit and mkvextract (Debian package mkvtoolnix) write
# and read them.
mcv_setting_names=(SOFTWARE CAMERAS SEED POINTS LANE MEASURE SEGMENT CALIBRATION RIG)

mcv__xml_escape() {
  local v="${1//&/&amp;}"
  v="${v//</&lt;}"
  v="${v//>/&gt;}"
  printf '%s' "${v//\"/&quot;}"
}

# mcv_write_settings FILE.mkv RIG: tags FILE.mkv with the variables
# setting_<NAME> and attaches RIG.
mcv_write_settings() {
  local file="$1" rig_file="$2" xml name var
  command -v mkvpropedit >/dev/null ||
    mcv_die 1 "mkvpropedit not found (Debian package mkvtoolnix): $file holds no settings"
  xml="$(mktemp)"
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo '<Tags><Tag><Targets><TargetTypeValue>50</TargetTypeValue></Targets>'
    for name in "${mcv_setting_names[@]}"; do
      var="setting_$name"
      printf '<Simple><Name>MCV_%s</Name><String>%s</String></Simple>\n' \
        "$name" "$(mcv__xml_escape "${!var-}")"
    done
    echo '</Tag></Tags>'
  } > "$xml"
  local status=0 mime=application/x-yaml
  case "$rig_file" in
    *.xml | *.XML) mime=application/xml ;;
    *.json | *.JSON) mime=application/json ;;
  esac
  mkvpropedit -q "$file" --tags "global:$xml" \
    --attachment-name "${rig_file##*/}" --attachment-mime-type "$mime" \
    --attachment-description "mcvolume rig calibration" --add-attachment "$rig_file" >&2 || status=$?
  rm -f "$xml"
  [ "$status" -eq 0 ] || mcv_die 1 "could not write the settings into $file (mkvpropedit status $status)"
}

# mcv_read_settings FILE.mkv DIR: sets recorded_<NAME> for every MCV_ tag
# of FILE.mkv, and extracts its rig attachment into DIR (recorded_rig_file);
# returns 1 when the file holds no settings.
mcv_read_settings() {
  local file="$1" dir="$2" xml name value line
  command -v mkvextract >/dev/null || mcv_die 1 "mkvextract not found (Debian package mkvtoolnix)"
  xml="$dir/tags.xml"
  mkvextract "$file" tags "$xml" >/dev/null 2>&1 || return 1
  [ -s "$xml" ] && grep -q '<Name>MCV_' "$xml" || return 1
  name=""
  while IFS= read -r line; do
    if [[ $line =~ \<Name\>MCV_([A-Z_]+)\</Name\> ]]; then
      name="${BASH_REMATCH[1]}"
    elif [ -n "$name" ] && [[ $line =~ \<String\>(.*)\</String\> ]]; then
      value="${BASH_REMATCH[1]}"
      value="${value//&lt;/<}"
      value="${value//&gt;/>}"
      value="${value//&quot;/\"}"
      value="${value//&apos;/\'}"
      printf -v "recorded_$name" '%s' "${value//&amp;/&}"
      name=""
    elif [[ $line =~ \<String/\> ]] && [ -n "$name" ]; then
      printf -v "recorded_$name" '%s' ""
      name=""
    fi
  done < "$xml"
  recorded_rig_file="$dir/${recorded_RIG:-rig.yml}"
  mkvextract "$file" attachments "1:$recorded_rig_file" >/dev/null 2>&1 || return 1
  return 0
}
