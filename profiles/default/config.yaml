# Default profile, picked up automatically from the repository root.
cores: 2
printshellcmds: false
show-failed-logs: true
rerun-incomplete: true
keep-incomplete: false
latency-wait: 5
# The only scheduled resource is cores: the greedy scheduler orders by priority and
# needs no ILP solver run per scheduling round (test config, back to back, twice each:
# 58-61 s against 62-68 s wall, 2-3 s less CPU outside the jobs; docs/performance.md).
scheduler: greedy
