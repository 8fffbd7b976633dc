version: 0.1.0
commit: 19a246f412f07d266fd87564ad3b49569109cc09
study: studies/drafts/gas_initial_stress.yaml
study_hash: fnv1a64:ba44fa8417771ad4
profile: ci
command:
- ./target/release/bentofrac
- run
- studies/drafts/gas_initial_stress.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- results/gas_initial_stress-ci
