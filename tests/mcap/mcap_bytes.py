"""MCAP files taken apart and edited here with struct and zlib after the specification's record
tables (opcode u8, length u64, little-endian fields), independent of bolter's reader: the
records of a file, the records inside an uncompressed chunk, and the CRCs to recompute after an
edit (Chunk.uncompressed_crc over its records, Data End over every byte before it)."""
import struct
import zlib

MAGIC = b"\x89MCAP0\r\n"
CHUNK, DATA_END, FOOTER, CHANNEL, MESSAGE = 0x06, 0x0F, 0x02, 0x04, 0x05


def records(buf, start, end):
    """(opcode, offset, content offset, content length) from start to end."""
    pos = start
    while pos < end:
        op, length = struct.unpack_from("<BQ", buf, pos)
        yield op, pos, pos + 9, length
        pos += 9 + length


def data_records(buf):
    """The data section's records: after the magic, up to and including Data End."""
    for r in records(buf, 8, len(buf)):
        yield r
        if r[0] == DATA_END:
            return


def chunk_layout(buf, content):
    """An uncompressed chunk's fields: (crc offset, records offset, records length)."""
    _start, _end, _size, _crc = struct.unpack_from("<QQQI", buf, content)
    comp_len = struct.unpack_from("<I", buf, content + 28)[0]
    assert comp_len == 0, "only uncompressed chunks are edited here"
    rec_len = struct.unpack_from("<Q", buf, content + 32)[0]
    return content + 24, content + 40, rec_len


def string_at(buf, pos):
    n = struct.unpack_from("<I", buf, pos)[0]
    return buf[pos + 4:pos + 4 + n].decode(), pos + 4 + n


def messages(buf):
    """Every Message of the uncompressed chunks: (topic, data offset, data length, chunk content
    offset), in file order."""
    topics = {}
    for op, _off, content, _length in data_records(buf):
        if op != CHUNK:
            continue
        _crc_at, rec_at, rec_len = chunk_layout(buf, content)
        for rop, _roff, rc, rl in records(buf, rec_at, rec_at + rec_len):
            if rop == CHANNEL:
                cid = struct.unpack_from("<H", buf, rc)[0]
                topics[cid] = string_at(buf, rc + 4)[0]
            elif rop == MESSAGE:
                cid = struct.unpack_from("<H", buf, rc)[0]
                yield topics[cid], rc + 22, rl - 22, content


def fix_crcs(buf):
    """Recomputes every uncompressed chunk's CRC and the Data End CRC (in place)."""
    for op, off, content, _length in data_records(buf):
        if op == CHUNK:
            crc_at, rec_at, rec_len = chunk_layout(buf, content)
            struct.pack_into("<I", buf, crc_at, zlib.crc32(bytes(buf[rec_at:rec_at + rec_len])))
        elif op == DATA_END:
            struct.pack_into("<I", buf, content, zlib.crc32(bytes(buf[:off])))


def without_summary(buf):
    """The file cut before Data End: what a recorder killed after its last flush leaves."""
    for op, off, _content, _length in data_records(buf):
        if op == DATA_END:
            return bytearray(buf[:off])
    raise ValueError("no Data End")


def first_chunk(buf):
    """(record offset, content offset) of the first Chunk."""
    for op, off, content, _length in data_records(buf):
        if op == CHUNK:
            return off, content
    raise ValueError("no chunk")
