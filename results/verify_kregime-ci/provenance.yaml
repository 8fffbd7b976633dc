version: 0.1.0
commit: 41efc7075c8d2a5db4e98f97928f6e65067263e4
study: studies/verify_kregime.yaml
study_hash: fnv1a64:00761bf3283c4532
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/verify_kregime.yaml
- --profile
- ci
- --out
- target/ci-results/verify_kregime
