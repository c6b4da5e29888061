# bash completion_test.sh COMPLETION_SCRIPT VISIONPIPE FIXTURE_PLUGIN_DIR SCRATCH  (from the source root)
#
# Sources the completion with bash-completion's helpers and completes command lines as bash
# would: the line split into COMP_WORDS at spaces and at COMP_WORDBREAKS characters (`=`), the
# cursor at its end, then _visionpipe called and COMPREPLY compared with what must (and must not)
# be offered. The words come from VISIONPIPE (`complete ...`), so a failure names the line.
set -uo pipefail

completion_script=$1
visionpipe=$2
fixture_plugins=$3
scratch=$4

source /usr/share/bash-completion/bash_completion
source "$completion_script"

# compopt only works inside a real completion; record what the completion asks of it.
compopt_calls=
compopt() { compopt_calls+=" $*"; }

failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# complete LINE: COMPREPLY for LINE with the cursor at its end; the program is $visionpipe.
complete_line() {
  local line="$visionpipe $1"
  local -a words=()
  local word= char i
  for ((i = 0; i < ${#line}; i++)); do
    char=${line:i:1}
    if [[ $char == ' ' ]]; then
      [[ -n $word ]] && words+=("$word")
      word=
    elif [[ $char == '=' ]]; then
      [[ -n $word ]] && words+=("$word")
      words+=("=")
      word=
    else
      word+=$char
    fi
  done
  words+=("$word")  # the word being completed, empty after a space
  COMP_WORDS=("${words[@]}")
  COMP_CWORD=$((${#words[@]} - 1))
  COMP_LINE=$line
  COMP_POINT=${#line}
  COMPREPLY=()
  compopt_calls=
  _visionpipe
  reply=$(printf '%s\n' "${COMPREPLY[@]}" | sort)
}

# expect LINE WORD...: every WORD offered.  expect_only LINE WORD...: exactly the WORDs.
# expect_not LINE WORD...: none of them.  expect_none LINE: nothing offered.
expect() {
  local line=$1 w
  shift
  complete_line "$line"
  for w in "$@"; do
    grep -qxF -- "$w" <<<"$reply" || fail "'$line' does not offer '$w'; offers: $(tr '\n' ' ' <<<"$reply")"
  done
}
expect_only() {
  local line=$1
  shift
  complete_line "$line"
  local wanted
  wanted=$(printf '%s\n' "$@" | sort)
  [[ $reply == "$wanted" ]] || fail "'$line' offers '$(tr '\n' ' ' <<<"$reply")', expected '$*'"
}
expect_not() {
  local line=$1 w
  shift
  complete_line "$line"
  for w in "$@"; do
    ! grep -qxF -- "$w" <<<"$reply" || fail "'$line' offers '$w'"
  done
}
expect_none() {
  complete_line "$1"
  [[ -z $reply ]] || fail "'$1' offers '$(tr '\n' ' ' <<<"$reply")', expected nothing"
}

# Sub-commands, the hidden `complete` not among them.
expect "" validate run compare sweep launch plugins describe graph schema data
expect_not "" complete
expect_only "r" run
expect_only "--plugin-path /tmp s" schema sweep
# Global options before a command; a sub-command's own options and the global ones after it.
expect "--" --plugin-path --verbose --version --help
expect "run --" --set --frames --threads --output --trace --realtime --no-file-checks --plugin-path --help
expect_not "run --" --format --report
expect_only "run --fr" --frames
expect "sweep --" --over --with --report --jobs --set
# An enumerated option's values: describe has markdown, validate does not.
expect_only "describe --format " json markdown text
expect_only "validate --format " json text
expect_only "plugins --format j" json
# Stages for describe, from the binary's plugins; --plugin-path on the line adds its stages.
expect "describe io.v" io.video
expect_not "describe io.v" image.canny
expect "describe im" image.canny image.convert image.statistics
expect_not "describe de" describe_fixture.probe
expect "--plugin-path $fixture_plugins describe de" describe_fixture.probe
# Pipeline files for the positional arguments; folders for DIR options, not files.
expect_only "run pipelines/demo/video-e" pipelines/demo/video-edges.yaml
expect "validate pipelines/demo/" pipelines/demo/passthrough.yaml pipelines/demo/video-edges.yaml
rm -rf "$scratch" && mkdir -p "$scratch/out.d" && touch "$scratch/out.txt"
expect_only "run pipelines/demo/video-edges.yaml --output $scratch/out" "$scratch/out.d"
expect "run pipelines/demo/video-edges.yaml --trace $scratch/out" "$scratch/out.txt"
# --set: NODE.KEY= of the pipeline on the line, the declared parameters the file does not set
# too (image.canny's l2_gradient, io.video's max_frames); no space after the `=`.
expect "run pipelines/demo/video-edges.yaml --set " video.path= video.camera= edges.low_threshold= \
  save_edges.every= edges.l2_gradient= video.max_frames=
expect_only "run pipelines/demo/video-edges.yaml --set edges.lo" edges.low_threshold=
[[ $compopt_calls == *"-o nospace"* ]] || fail "--set completion does not ask for no space after '='"
expect_none "run --set edges.lo"  # no pipeline on the line yet: nothing to name
expect_none "run pipelines/demo/video-edges.yaml --set edges.low_threshold="
# Node ids after subgraph expansion (pairs.yaml: one instance per stereo pair of the rig).
complete_line "sweep pipelines/panoramic/pairs.yaml --over pair0/"
[[ $reply == *pair0/* ]] || fail "'sweep pipelines/panoramic/pairs.yaml --over pair0/' offers no pair0/ node: $reply"
# A command's own sub-commands (data list|verify), then the sub-command's options and values.
expect_only "data " list verify
expect_only "data v" verify
expect "data verify --" --dataset --catalogue --format --plugin-path
expect_only "data list --format " json text
# A stage name position takes no file, and plugins takes no positional.
expect_none "plugins x"

rm -rf "$scratch"
if ((failures > 0)); then
  echo "$failures completion case(s) failed"
  exit 1
fi
echo "all completion cases passed"
