# The script behind docs/images/live.png (scripts/live_figure.sh): on the bundled head-on
# scenario, where the facial nerve is untouchable from the start, the tool is brought down the
# microscope's axis toward it, 0.5 mm a wheel notch, until its aura meets the nerve. The format:
# docs/live.md "Scripts".
events:
  - {t: 0.3, move: [320, 240]}
  - {t: 0.5, scroll: 2}
  - {t: 0.7, scroll: 2}
  - {t: 0.9, scroll: 2}
  - {t: 1.1, scroll: 2}
  - {t: 1.3, scroll: 2}
  - {t: 1.5, scroll: 1}
