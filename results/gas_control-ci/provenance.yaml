version: 0.1.0
commit: a03023b593bc15750b01447f2de9bb0a55f181ee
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
