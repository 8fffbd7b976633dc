version: 0.1.0
commit: 0eeab4b99f43269b82d7a3ed17ec5bc6b2019bc3
study: studies/verify_terzaghi.yaml
study_hash: fnv1a64:2633fae48c971887
profile: null
command:
- target/release/bentofrac
- run
- studies/verify_terzaghi.yaml
