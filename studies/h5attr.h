// h5attr.h: the small HDF5 helpers the results writers and readers share (studies/h5io.c,
// reports/results.c, reports/rankio.c): UTF-8 string type, scalar attributes written and read
// with bounds (a hostile file may give an attribute any shape or type).
#ifndef ASWS_H5ATTR_H
#define ASWS_H5ATTR_H

#include <hdf5.h>
#include <stddef.h>
#include <stdint.h>

// A variable-length UTF-8 string type (close it with H5Tclose).
hid_t asws_h5StrType(void);

// Write a scalar attribute: a string (NULL: ""), or a 64-bit integer. 0, or -1.
int asws_h5AttrStr(hid_t obj, const char* name, const char* val);
int asws_h5AttrI64(hid_t obj, const char* name, int64_t v);

// The attribute `name` of obj when it exists with exactly one element (close it with H5Aclose),
// else -1.
hid_t asws_h5ScalarAttr(hid_t obj, const char* name);

// A scalar integer attribute, or dflt when it is absent, not one element, or not an integer.
int64_t asws_h5ReadAttrI64(hid_t obj, const char* name, int64_t dflt);

// A scalar variable-length string attribute into out (truncated to cap); "" when it is absent,
// not one element, or not such a string.
void asws_h5ReadAttrStr(hid_t obj, const char* name, char* out, size_t cap);

// The time now as UTC ISO 8601 ("2026-01-31T12:00:00Z"), for the files' timestamps.
void asws_utcNow(char* buf, size_t cap);

// A 1-D dataset of n numbers (file type ft, memory type mt) with its units and long_name
// attributes. 0, or -1.
int asws_h5WriteNumbers1(hid_t loc, const char* name, hid_t ft, hid_t mt, hsize_t n, const void* v,
                         const char* units, const char* long_name);

#endif  // ASWS_H5ATTR_H
