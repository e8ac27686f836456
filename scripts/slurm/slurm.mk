# Slurm targets for acs3d. The main Makefile has `include scripts/slurm/slurm.mk`.
#
#   make slurm-sweep EXPERIMENT=experiments/sweep-full.toml SHARDS=64   submit array + merge job
#   make test-slurm [SLURM_TEST_EXPERIMENT=experiments/ci.toml]         real-Slurm test (root)
#
# slurm-sweep passes SBATCH_EXTRA, ACS3D_BIN, ACS3D_SHARD_ROOT, ACS3D_RESULTS through the
# environment (see scripts/slurm/submit.sh --help). test-slurm builds the release binary first
# unless ACS3D_BIN names one. See docs/cluster.md.

ACS3D_SLURM_DIR := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))

.PHONY: slurm-sweep test-slurm

slurm-sweep:
	$(ACS3D_SLURM_DIR)/submit.sh $(or $(EXPERIMENT),experiments/sweep-full.toml) $(or $(SHARDS),64)

test-slurm:
	$(if $(ACS3D_BIN),,cargo build --release -p acs3d)
	$(ACS3D_SLURM_DIR)/ci-test.sh $(or $(SLURM_TEST_EXPERIMENT),experiments/ci.toml)
