# The script behind docs/images/live.png (scripts/live_figure.sh): on the bundled head-on
# scenario, where the facial nerve is untouchable from the start, three models are plotted and
# the tool is brought down the microscope's axis toward the nerve, 0.5 mm a wheel notch, until
# its aura meets it; the tumour is clicked (marked untouchable) on the way. The format:
# docs/live.md "Scripts".
events:
  - {t: 0.1, plot: sum}
  - {t: 0.1, plot: tip_probe}
  - {t: 0.3, click: [425, 322]}
  - {t: 0.5, scroll: 2}
  - {t: 0.7, scroll: 2}
  - {t: 0.9, scroll: 2}
  - {t: 1.1, scroll: 2}
  - {t: 1.3, scroll: 2}
  - {t: 1.5, scroll: 1}
