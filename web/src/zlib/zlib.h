/* The one zlib function the decoder calls, crc32 (the CRC-32 of ISO 3309 / ITU-T V.42 that
 * unit_crc32 is, clause 8.2), for the WebAssembly build, which has no zlib to link. crc32.cpp
 * implements it. */
#ifndef D3DMC_WEB_ZLIB_H
#define D3DMC_WEB_ZLIB_H

#ifdef __cplusplus
extern "C" {
#endif

typedef unsigned char Bytef;
typedef unsigned int uInt;
typedef unsigned long uLong;
#define Z_NULL 0

/* crc32(0, Z_NULL, 0) is the initial value; crc32(crc, buf, len) continues crc over len bytes. */
uLong crc32(uLong crc, const Bytef* buf, uInt len);

#ifdef __cplusplus
}
#endif

#endif
