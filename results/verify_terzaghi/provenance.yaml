version: 0.1.0
commit: 4103d786d50722ae399f45d23d778c137383309f
study: studies/verify_terzaghi.yaml
study_hash: fnv1a64:2633fae48c971887
profile: null
command:
- ./target/release/bentofrac
- run
- studies/verify_terzaghi.yaml
- --out
- /tmp/ci-runs/terz-main
