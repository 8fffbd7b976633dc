version: 0.1.0
commit: 16105af14912e77b188d5a9f79b0fc1c9a32eb38
study: studies/verify_kregime.yaml
study_hash: fnv1a64:5e285b70f42484df
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/verify_kregime.yaml
- --profile
- ci
- --out
- target/ci-results/verify_kregime
