"""Campaigns: a matrix of whole contests (mazes x noise seeds x settings x modes x algorithms) run
on one board kind, locally or on a Dask cluster, one result row per run, resumable, with a report.

spec.py reads and checks the TOML campaign file; matrix.py expands it into cells (one task each,
self-contained: the maze travels as text); contest.py runs one cell on its board; results.py
keeps the rows (CSV, appended row by row); executors.py runs the cells (local processes or Dask);
runner.py ties them together; report.py writes the summary, the plots and the HTML page.
docs/CAMPAIGNS.md describes it all.
"""
from groundstation.campaign.spec import CampaignError, CampaignSpec, load_campaign

__all__ = ["CampaignError", "CampaignSpec", "load_campaign"]
