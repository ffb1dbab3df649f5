"""Draw docs/figures/conventions.png with pushplan's own plotting code.

Run from the repository root: ``python docs/figures/make_conventions.py``.
"""

from __future__ import annotations

from pathlib import Path

from pushplan.plotting import plot_conventions, pyplot, save_figure


def main() -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 6.2))
    plot_conventions(ax)
    fig.tight_layout()
    save_figure(fig, Path(__file__).with_name("conventions.png"), force=True)


if __name__ == "__main__":
    main()
