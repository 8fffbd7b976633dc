version: 0.1.0
commit: 72a1ff5835f55bc4c200ed10e007e7c783f2fcab
study: studies/verify_terzaghi.yaml
study_hash: fnv1a64:2633fae48c971887
profile: null
command:
- /work/main/target/release/bentofrac
- run
- studies/verify_terzaghi.yaml
