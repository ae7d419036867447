"""Decoding the text files of a campaign: records (LVM, CSV), the run sheet, ``campaign.yaml``.

What lab software and spreadsheets write: UTF-8 (with or without a byte-order mark), UTF-16
with its byte-order mark (a spreadsheet's "Unicode text"), and Windows-1252 on a western Windows
system (LabVIEW's ``°C``; Excel's plain "CSV" of a note with ``é``).
"""

from __future__ import annotations

#: byte-order marks of UTF-16 text (little and big endian)
UTF16_BOMS = (b"\xff\xfe", b"\xfe\xff")


def decode_text(raw: bytes) -> tuple[str, str]:
    """Decode the bytes of a lab or spreadsheet text file: ``(text, encoding)``.

    UTF-16 when the bytes start with its byte-order mark, UTF-8 (a byte-order mark is dropped)
    when the bytes are valid UTF-8, else Windows-1252 (bytes it leaves undefined become U+FFFD).
    """
    if raw.startswith(UTF16_BOMS):
        try:
            return raw.decode("utf-16"), "utf-16"
        except UnicodeDecodeError:
            pass
    try:
        return raw.decode("utf-8-sig"), "utf-8"
    except UnicodeDecodeError:
        return raw.decode("cp1252", errors="replace"), "cp1252"
