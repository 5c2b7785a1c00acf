"""wavebroker's validation: metrics, readers, scenarios, runs, results pages and run reports.

`python3 -m validation --help` from the repository root lists the subcommands. Standard
library plus numpy, scipy, matplotlib and h5py (Debian: python3-numpy, python3-scipy,
python3-matplotlib, python3-h5py; scripts/setup.sh installs them).
"""
