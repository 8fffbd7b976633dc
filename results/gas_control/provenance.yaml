version: 0.1.0
commit: 76687685b624435dc1f508a83b1122b61c0be28b
study: studies/gas_control.yaml
study_hash: fnv1a64:fce4f15e5cb4a950
profile: null
command:
- /tmp/h/bf38
- run
- studies/gas_control.yaml
- --jobs
- '1'
- --out
- /tmp/paper/gc38
