version: 0.1.0
commit: 1df50a9e8172b46af40cf5f13788cb8fbc2bf655
study: studies/mesh_convergence_rfc.yaml
study_hash: fnv1a64:74d85ce3c5e5bcfc
profile: ci
command:
- /work/ci-target/release/bentofrac
- run
- studies/mesh_convergence_rfc.yaml
- --profile
- ci
- --out
- target/ci-results/mesh_convergence_rfc
