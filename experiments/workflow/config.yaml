# The experiment the workflow runs; override any key with --config KEY=VALUE.
experiment: experiments/demo.toml
out: out/demo
epobvh: build/release/bin/epobvh
