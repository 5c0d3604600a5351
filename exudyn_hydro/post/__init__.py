"""Post-processing that stands apart from the solvers: it reads result files only.

``results`` (append-only run files), ``spectra`` (spectrograms, waterfalls, order tracking,
oil-whip onset detection), ``plots`` (PNG figures of a run-up).
"""
