"""d3dmc decoder for Python, over the library's C API (libd3dmc.so) with ctypes.

    import d3dmc
    with d3dmc.Decoder("anim.d3dmc") as decoder:
        print(decoder.info)                 # lattice origin and step, frame count, time scale
        for frame in decoder:               # frames pulled one at a time
            frame.positions                 # numpy float32 array (vertices, 3), when numpy is there
            frame.lattice, frame.faces      # int32 and uint32 arrays (vertices, 3) and (faces, 3)

Without numpy the arrays are lists of 3-tuples. The library is looked for in D3DMC_LIBRARY,
then beside this file's install prefix, then where the system finds libraries.
"""
import ctypes
import ctypes.util
import os

try:
    import numpy
except ImportError:  # the lists of tuples instead
    numpy = None

__all__ = ["Decoder", "Frame", "Error", "library_version"]


class Error(Exception):
    """A stream that does not decode, or a file that cannot be read: what and where."""


class _StreamInfo(ctypes.Structure):
    _fields_ = [("version_major", ctypes.c_int), ("version_minor", ctypes.c_int),
                ("frame_count", ctypes.c_uint32), ("position_bits", ctypes.c_int),
                ("lattice_origin", ctypes.c_double * 3), ("lattice_step", ctypes.c_double),
                ("time_scale", ctypes.c_uint32)]


class _Frame(ctypes.Structure):
    _fields_ = [("index", ctypes.c_uint32), ("time", ctypes.c_uint32), ("intra", ctypes.c_int),
                ("vertex_count", ctypes.c_uint32), ("face_count", ctypes.c_uint32),
                ("lattice", ctypes.POINTER(ctypes.c_int32)), ("faces", ctypes.POINTER(ctypes.c_uint32)),
                ("hash_checked", ctypes.c_int)]


def _load():
    candidates = []
    if os.environ.get("D3DMC_LIBRARY"):
        candidates.append(os.environ["D3DMC_LIBRARY"])
    here = os.path.dirname(os.path.abspath(__file__))
    for up in ("../../..", "../..", ".."):
        candidates.append(os.path.normpath(os.path.join(here, up, "lib", "libd3dmc.so.1")))
    found = ctypes.util.find_library("d3dmc")
    if found:
        candidates.append(found)
    for candidate in candidates:
        if os.path.exists(candidate) or candidate == found:
            lib = ctypes.CDLL(candidate)
            break
    else:
        raise ImportError("libd3dmc.so not found: set D3DMC_LIBRARY to its path")
    lib.d3dmc_version.restype = ctypes.c_char_p
    lib.d3dmc_last_error.restype = ctypes.c_char_p
    lib.d3dmc_decoder_open_file.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_void_p)]
    lib.d3dmc_decoder_open_memory.argtypes = [ctypes.c_void_p, ctypes.c_size_t, ctypes.POINTER(ctypes.c_void_p)]
    lib.d3dmc_decoder_info.restype = ctypes.POINTER(_StreamInfo)
    lib.d3dmc_decoder_info.argtypes = [ctypes.c_void_p]
    lib.d3dmc_decoder_next.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Frame)]
    lib.d3dmc_frame_positions.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Frame), ctypes.POINTER(ctypes.c_float)]
    lib.d3dmc_decoder_close.argtypes = [ctypes.c_void_p]
    return lib


_lib = _load()


def library_version():
    return _lib.d3dmc_version().decode()


def _rows(pointer, rows, kind):
    """rows x 3 values from a C array, copied (the library reuses its buffers)."""
    if rows == 0:
        return numpy.zeros((0, 3), dtype=kind) if numpy is not None else []
    if numpy is not None:
        return numpy.ctypeslib.as_array(pointer, shape=(rows, 3)).astype(kind, copy=True)
    flat = pointer[:3 * rows]
    return [tuple(flat[3 * i:3 * i + 3]) for i in range(rows)]


class Frame:
    """One decoded frame: index, time (ticks), intra (starts a GOM), lattice, faces, positions."""

    def __init__(self, index, time, intra, hash_checked, lattice, faces, positions):
        self.index, self.time, self.intra, self.hash_checked = index, time, intra, hash_checked
        self.lattice, self.faces, self.positions = lattice, faces, positions


class Decoder:
    """Opens a stream (a path, "-" for standard input, or bytes) and reads its header."""

    def __init__(self, source):
        self._handle = ctypes.c_void_p()
        if isinstance(source, (bytes, bytearray)):
            self._data = ctypes.create_string_buffer(bytes(source), len(source))  # kept alive
            status = _lib.d3dmc_decoder_open_memory(self._data, len(source), ctypes.byref(self._handle))
        else:
            status = _lib.d3dmc_decoder_open_file(os.fsencode(source), ctypes.byref(self._handle))
        if status != 0:
            raise Error(_lib.d3dmc_last_error().decode(errors="replace"))
        raw = _lib.d3dmc_decoder_info(self._handle).contents
        self.info = {name: (list(getattr(raw, name)) if name == "lattice_origin" else getattr(raw, name))
                     for name, _ in _StreamInfo._fields_}

    def __iter__(self):
        return self

    def __next__(self):
        if not self._handle:
            raise StopIteration
        frame = _Frame()
        status = _lib.d3dmc_decoder_next(self._handle, ctypes.byref(frame))
        if status == 0:
            raise StopIteration
        if status < 0:
            raise Error(_lib.d3dmc_last_error().decode(errors="replace"))
        n = frame.vertex_count
        xyz = (ctypes.c_float * (3 * n))()
        _lib.d3dmc_frame_positions(self._handle, ctypes.byref(frame), xyz)
        positions = _rows(ctypes.cast(xyz, ctypes.POINTER(ctypes.c_float)), n,
                          numpy.float32 if numpy is not None else float)
        return Frame(frame.index, frame.time, bool(frame.intra), bool(frame.hash_checked),
                     _rows(frame.lattice, n, numpy.int32 if numpy is not None else int),
                     _rows(frame.faces, frame.face_count, numpy.uint32 if numpy is not None else int), positions)

    def close(self):
        if self._handle:
            _lib.d3dmc_decoder_close(self._handle)
            self._handle = ctypes.c_void_p()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        self.close()
