"""What the browser does to the page's widgets, done in-process by the page tests."""

import base64


def commit(widget, text) -> None:
    """A number field committed (Enter): its text, then one more commit."""
    widget.text = str(text)
    widget.commits += 1


def upload(widget, data: bytes, name: str) -> None:
    """A file accepted by an upload field: its name and content, then one more upload."""
    widget.filename = name
    widget.data = base64.b64encode(data).decode()
    widget.uploads += 1


SMALLEST_PLOT_HEIGHT = 250
"""The smallest height a page gives a figure [px]: enough for its axis labels and a
readable curve (a student saw plots drawn about 100 px high)."""


def assert_no_plot_is_squashed(layout) -> None:
    """Every Bokeh figure in ``layout`` has a height of its own, at least
    :data:`SMALLEST_PLOT_HEIGHT`."""
    import panel as pn
    from bokeh.plotting import figure

    figures = [pane.object for pane in layout.select(pn.pane.Bokeh)
               if isinstance(pane.object, figure)]  # fmt: skip
    assert figures
    for fig in figures:
        assert fig.height is not None and fig.height >= SMALLEST_PLOT_HEIGHT, fig.title.text
