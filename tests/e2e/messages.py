# SPDX-License-Identifier: LGPL-2.1-or-later
"""The element messages of a pipeline run to its end, for the end-to-end
tests: an ERROR, or a minute without any message, ends the run with an
exception; the pipeline is stopped whatever happens."""

import gi

gi.require_version("Gst", "1.0")
from gi.repository import Gst  # noqa: E402

STALL_SECONDS = 60


def element_messages(description):
    """Yields the structure of each element message until EOS."""
    pipe = Gst.parse_launch(description)
    bus = pipe.get_bus()
    pipe.set_state(Gst.State.PLAYING)
    try:
        while True:
            msg = bus.timed_pop_filtered(
                STALL_SECONDS * Gst.SECOND, Gst.MessageType.ELEMENT |
                Gst.MessageType.EOS | Gst.MessageType.ERROR)
            if msg is None:
                raise RuntimeError("the pipeline stalled")
            if msg.type == Gst.MessageType.ERROR:
                raise RuntimeError(str(msg.parse_error()))
            if msg.type == Gst.MessageType.EOS:
                return
            yield msg.get_structure()
    finally:
        pipe.set_state(Gst.State.NULL)
