version: 0.1.0
commit: da1fbe2f7e0b41b1b39a8d7bec13fd6fc8a91bb0
study: studies/verify_two_phase.yaml
study_hash: fnv1a64:fa38dd947a7f253b
profile: null
command:
- ./target/release/bentofrac
- run
- studies/verify_two_phase.yaml
