version: 0.1.0
commit: c3746d4b3a3797fc9bbf6352ea4dec1919424c75
study: studies/gas_control.yaml
study_hash: fnv1a64:fce4f15e5cb4a950
profile: null
command:
- /tmp/bf_c374
- run
- studies/gas_control.yaml
- --jobs
- '2'
- --out
- /tmp/paper/gc_fix
