#!/usr/bin/env bash
# Constrictions per shared real mesh (docs/skeleton_eval.md, "Ninth session"): one column per setting.
#   scripts/real_constrictions.sh "LABEL:OPTIONS" ...   (run from the worktree root, after building reebtool)
# e.g. scripts/real_constrictions.sh "defaults:" "combination:--section-prominence 0.02 --limb-base 0 --limb-merge 0.6 --merge-radius 0.75"
set -u
R=${REEBTOOL:-build/apps/reebtool/reebtool}
D=${DATA:-../shared/data}
meshes=$(ls $D/cgal/*.off; ls $D/psb/off/*.off; echo $D/anim/horse-gallop/0001.obj)
printf "| mesh |"; for s in "$@"; do printf " %s |" "${s%%:*}"; done; printf "\n|---|"; for s in "$@"; do printf -- "---:|"; done; printf "\n"
declare -A sum
for m in $meshes; do
  printf "| %s |" "$(basename $m)"
  for s in "$@"; do
    opts=${s#*:}
    # shellcheck disable=SC2086
    if $R skeleton "$m" -o /tmp/real_constrictions.$$.json $opts 2>/dev/null; then
      c=$(grep -c '"type": "constriction"' /tmp/real_constrictions.$$.json)
    else
      c=FAIL
    fi
    printf " %s |" "$c"
    sum[$s]=$(( ${sum[$s]:-0} + ${c//FAIL/0} ))
  done
  printf "\n"
done
printf "| **sum** |"; for s in "$@"; do printf " **%s** |" "${sum[$s]}"; done; printf "\n"
rm -f /tmp/real_constrictions.$$.json
