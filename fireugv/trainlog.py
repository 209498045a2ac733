"""A training run's logs: rows appended to a CSV (``train.csv``, ``eval.csv``) and, when it is
installed, to TensorBoard; and the cut a resumed run makes to its logs."""

from __future__ import annotations

import csv
import io
from pathlib import Path

from .runmeta import atomic_write_text


class CsvLog:
    """Rows appended to a CSV (and to TensorBoard, under ``<folder>/tb``, when it is installed).

    Parameters
    ----------
    path : the CSV file; its header is the first row's keys (or, appending, the file's own).
    resume : append to ``path`` when it exists, else start it afresh.
    """

    def __init__(self, path: Path, resume: bool):
        self.path, self.fh, self.writer = path, None, None
        self.append = resume and path.exists()
        self.tb = None
        try:
            from torch.utils.tensorboard import SummaryWriter

            self.tb = SummaryWriter(str(path.parent / "tb"))
        except ImportError:
            pass

    def write(self, row: dict) -> None:
        """Append ``row`` (a ``step`` key and scalars); keys outside the file's columns are dropped."""
        if self.fh is None:
            fields = list(row)
            if self.append:  # the file's own columns (a run resumed by an older version has fewer)
                with self.path.open(newline="") as fh:
                    fields = next(csv.reader(fh), None) or fields
            self.fh = self.path.open("a" if self.append else "w", newline="")
            self.writer = csv.DictWriter(self.fh, fieldnames=fields, extrasaction="ignore")
            if not self.append:
                self.writer.writeheader()
        self.writer.writerow(row)
        self.fh.flush()
        if self.tb is not None:
            for k, v in row.items():
                if k != "step":
                    self.tb.add_scalar(f"{self.path.stem}/{k}", v, row["step"])

    def close(self) -> None:
        if self.fh is not None:
            self.fh.close()
        if self.tb is not None:
            self.tb.close()


def drop_rows_after(path: Path, step: int) -> None:
    """Rewrite the CSV log ``path`` (atomically) without its rows past ``step``.

    A run killed between checkpoints logged rows after its last one; resumed from it, the run logs
    those steps again, so without this they would appear twice, the later copies from another
    history. Rows cut short by a kill are dropped too; a file without such rows is left as it is.
    """
    if not path.exists():
        return
    with path.open(newline="") as fh:
        lines = list(csv.reader(fh))
    if len(lines) < 2:
        return
    head, rows = lines[0], [r for r in lines[1:] if len(r) == len(lines[0])]
    col = head.index("step")
    kept = [r for r in rows if int(float(r[col])) <= step]
    if len(kept) == len(lines) - 1:
        return
    text = io.StringIO()
    csv.writer(text).writerows([head, *kept])
    atomic_write_text(path, text.getvalue())
