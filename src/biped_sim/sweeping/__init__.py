"""The sweep machinery, which knows no study: sweep and study specs, a spec's runs on a pool or a
cluster into its results file, replicas and the runs at an edge, generated text in a page, and
the registry of the analyses and studies a spec names (`biped_sim.studies` fills it)."""
