version: 0.1.0
commit: 72a1ff5835f55bc4c200ed10e007e7c783f2fcab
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
