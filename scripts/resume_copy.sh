# Sourced by check_committed_resume.sh and advice.sh (--check-resume); needs $WORK, a scratch folder.
# resume_copy FOLDER OVERRIDES...: resume a copy of the committed sweep FOLDER with the command that
# made it (a copy, because a resume rewrites the sweep's multirun.yaml and report; a packed study is
# unpacked on the copy); prints what the sweeper said, and fails unless it launched 0 runs.
resume_copy() {
  local from=$1 copy out
  shift
  copy="$WORK/$(echo "$from" | tr / _)"
  cp -r "$from" "$copy"
  echo "== $from"
  out=$(pba-bench -m "$@" hydra.sweep.dir="$copy" 2>&1 | grep -E "already complete|error|repairing" || true)
  echo "$out"
  echo "$out" | grep -q "launching 0$"
}
