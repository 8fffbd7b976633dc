version: 0.1.0
commit: 19a246f412f07d266fd87564ad3b49569109cc09
study: studies/drafts/gas_control.yaml
study_hash: fnv1a64:5631a0221f17266a
profile: ci
command:
- ./target/release/bentofrac
- run
- studies/drafts/gas_control.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- results/gas_control-ci
