version: 0.1.0
commit: aa9d4a73a7eede8c2fda0a0c02af798c8805fb9a
study: studies/water_anisotropic_gfc.yaml
study_hash: fnv1a64:45f942bd83a3b597
profile: ci
command:
- /work/main/target/release/bentofrac
- run
- studies/water_anisotropic_gfc.yaml
- --profile
- ci
- --out
- target/ci-results/water_anisotropic_gfc
