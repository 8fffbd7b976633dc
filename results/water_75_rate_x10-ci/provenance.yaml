version: 0.1.0
commit: f6a27c2a4ef9b4c7cd314966a42819ebcedb1aab
study: studies/water_75_rate_x10.yaml
study_hash: fnv1a64:c75e8a1a9c291155
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_75_rate_x10.yaml
- --profile
- ci
- --out
- target/ci-results/water_75_rate_x10
