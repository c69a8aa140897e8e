"""Reading a recorded Meshcat page: the commands it replays."""

import base64
import re


def decoded_commands(html: str) -> bytes:
    """The msgpack commands the page replays, concatenated (base64 data URLs)."""
    blobs = re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)", html)
    return b"".join(base64.b64decode(blob) for blob in blobs)
