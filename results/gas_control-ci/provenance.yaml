version: 0.1.0
commit: 41efc7075c8d2a5db4e98f97928f6e65067263e4
study: studies/gas_control.yaml
study_hash: fnv1a64:fce4f15e5cb4a950
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/gas_control.yaml
- --profile
- ci
- --out
- target/ci-results/gas_control
