version: 0.1.0
commit: aa9d4a73a7eede8c2fda0a0c02af798c8805fb9a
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
