"""Matplotlib figures of a report, one module per family; each function writes PNG files.

Figures are drawn on :class:`matplotlib.figure.Figure` objects with the Agg canvas, never
through pyplot's global state, so building a report opens no window and needs no display.
"""
