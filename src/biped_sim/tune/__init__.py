"""The tuner (`biped-sim tune`): a search of a controller file's keys for robustness, on Optuna.

`spec` reads a tune spec (the base controller, the search space, the cells and how each is
scored); `score` judges a cell from its runs' ground-truth figures; `study` runs the trials on a
process pool or a Dask cluster into the study's storage; `report` writes the best trial as a
controller file, the summary, the plots and the held-out cells' table.
"""
