# tools/campaign.mk: Monte Carlo campaigns on Dask (tools/campaign/README.md).
#   make campaign                        the smoke campaign (32 half-orbit 1U runs, about a minute)
#   make campaign CAMPAIGN=FILE.toml     any campaign file, e.g. tools/campaign/campaigns/mission-3u.toml
# Results in build/campaign/<name>/ (results.parquet, report/report.md); the figures go to
# build/results/campaign-<file name>.json for tools/figures.py update.
CAMPAIGN ?= tools/campaign/campaigns/smoke.toml
CAMPAIGN_ARGS ?=

.PHONY: campaign
campaign: setup $(BIN)/adcs-sil
	$(PY) tools/campaign/cli.py run $(CAMPAIGN) --record campaign-$(basename $(notdir $(CAMPAIGN))) $(CAMPAIGN_ARGS)
