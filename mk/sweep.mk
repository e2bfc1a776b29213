# Sweeps beyond one machine (tools/sweep/, docs/experiments.md "Studies on several machines").
# GNU parallel runs the sharded sweep in `make test`; `make test-slurm` starts a one-node Slurm
# cluster of its own, submits a job array and checks the merged report (root; installs
# slurm-wlm, which is not part of `make test`).
DEB_PACKAGES += parallel

.PHONY: test-slurm slurm-deps
# slurm-deps: installs slurm-wlm when missing (root, Debian); CI runs it early, in the background.
slurm-deps:
	@command -v slurmctld >/dev/null || { [ "$$(id -u)" = 0 ] && \
	  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm; } \
	    >$(or $(TMPDIR),/tmp)/soccer-slurm-deps.log 2>&1; } || \
	  { echo "test-slurm: needs slurm-wlm (apt-get install slurm-wlm) and root"; exit 1; }
test-slurm: check-deps slurm-deps
	@$(MAKE) --no-print-directory $(BUILD)/bin/experiments
	@sh tests/sweep/slurm_cluster.sh $(BUILD)/bin/experiments
