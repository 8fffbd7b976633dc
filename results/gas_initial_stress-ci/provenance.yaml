version: 0.1.0
commit: c3746d4b3a3797fc9bbf6352ea4dec1919424c75
study: studies/drafts/gas_initial_stress.yaml
study_hash: fnv1a64:e611dff864476030
profile: ci
command:
- /tmp/bf_c374
- run
- studies/drafts/gas_initial_stress.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/dci_gas_initial_stress
