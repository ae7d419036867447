"""Decoding the text files of a campaign: records (LVM, CSV), the run sheet, ``campaign.yaml``.

What lab software and spreadsheets write: UTF-8 (with or without a byte-order mark), UTF-16
with its byte-order mark (a spreadsheet's "Unicode text"), and Windows-1252 on a western Windows
system (LabVIEW's ``°C``; Excel's plain "CSV" of a note with ``é``).  The function lives in
:mod:`smartrotor.fileio`, where rotor files (read by :mod:`smartrotor.config`) use it too.
"""

from smartrotor.fileio import UTF16_BOMS, decode_text

__all__ = ["UTF16_BOMS", "decode_text"]
