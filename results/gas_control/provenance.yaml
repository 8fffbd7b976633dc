version: 0.1.0
commit: df0bf36806c46d4c62c40a62e069e8193ec45171
study: studies-df0bf36/gas_control.yaml
study_hash: fnv1a64:f7d1cc36d60a968d
profile: null
command:
- ./bf-df0bf36
- run
- studies-df0bf36/gas_control.yaml
- --jobs
- '1'
- --only
- fracturing
- --out
- /work/paper/gc-exact
