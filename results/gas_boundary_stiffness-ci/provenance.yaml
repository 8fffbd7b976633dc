version: 0.1.0
commit: c3746d4b3a3797fc9bbf6352ea4dec1919424c75
study: studies/drafts/gas_boundary_stiffness.yaml
study_hash: fnv1a64:c8ea565e679ec776
profile: ci
command:
- /tmp/bf_c374
- run
- studies/drafts/gas_boundary_stiffness.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/dci_gas_boundary_stiffness
