"""Monte Carlo campaigns of dispersed closed-loop runs on Dask distributed (README.md here).
The modules import each other by name: put this folder on sys.path (cli.py does)."""
