# Default profile, picked up automatically from the repository root.
cores: 2
printshellcmds: false
show-failed-logs: true
rerun-incomplete: true
keep-incomplete: false
latency-wait: 5
