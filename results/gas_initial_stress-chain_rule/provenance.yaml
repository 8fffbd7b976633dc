version: 0.1.0
commit: df0bf36806c46d4c62c40a62e069e8193ec45171
study: studies-df0bf36/gas_initial_stress.yaml
study_hash: fnv1a64:602fd8ed435e5aed
profile: chain_rule
command:
- ./bf-df0bf36
- run
- studies-df0bf36/gas_initial_stress.yaml
- --jobs
- '1'
- --only
- sigma_v=6.8MPa
- --out
- /work/paper/gis-chain
- --profile
- chain_rule
