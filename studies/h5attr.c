// h5attr.c: see h5attr.h.
#include "h5attr.h"

#include <stdbool.h>
#include <stdio.h>
#include <time.h>

hid_t asws_h5StrType(void) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

int asws_h5AttrStr(hid_t obj, const char* name, const char* val) {
  hid_t t = asws_h5StrType(), sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
  const char* v = val ? val : "";
  herr_t rc = a >= 0 ? H5Awrite(a, t, &v) : -1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  return rc < 0 ? -1 : 0;
}

int asws_h5AttrI64(hid_t obj, const char* name, int64_t v) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name, H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
  herr_t rc = a >= 0 ? H5Awrite(a, H5T_NATIVE_INT64, &v) : -1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  return rc < 0 ? -1 : 0;
}

hid_t asws_h5ScalarAttr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return -1;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return -1;
  hid_t sp = H5Aget_space(a);
  hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
  if (sp >= 0) H5Sclose(sp);
  if (np != 1) {
    H5Aclose(a);
    return -1;
  }
  return a;
}

int64_t asws_h5ReadAttrI64(hid_t obj, const char* name, int64_t dflt) {
  hid_t a = asws_h5ScalarAttr(obj, name);
  if (a < 0) return dflt;
  hid_t ft = H5Aget_type(a);
  int64_t v = dflt;
  if (ft < 0 || H5Tget_class(ft) != H5T_INTEGER || H5Aread(a, H5T_NATIVE_INT64, &v) < 0) v = dflt;
  if (ft >= 0) H5Tclose(ft);
  H5Aclose(a);
  return v;
}

void asws_h5ReadAttrStr(hid_t obj, const char* name, char* out, size_t cap) {
  if (cap) out[0] = '\0';
  hid_t a = asws_h5ScalarAttr(obj, name);
  if (a < 0) return;
  hid_t ft = H5Aget_type(a);
  const bool vstr = ft >= 0 && H5Tget_class(ft) == H5T_STRING && H5Tis_variable_str(ft) > 0;
  if (ft >= 0) H5Tclose(ft);
  if (vstr && cap) {
    hid_t t = asws_h5StrType();
    char* v = NULL;
    if (H5Aread(a, t, &v) >= 0 && v) {
      snprintf(out, cap, "%s", v);
      hid_t sp = H5Aget_space(a);
      H5Dvlen_reclaim(t, sp, H5P_DEFAULT, &v);
      H5Sclose(sp);
    }
    H5Tclose(t);
  }
  H5Aclose(a);
}

int asws_h5WriteNumbers1(hid_t loc, const char* name, hid_t ft, hid_t mt, hsize_t n, const void* v,
                         const char* units, const char* long_name) {
  hid_t sp = H5Screate_simple(1, &n, NULL);
  hid_t d = H5Dcreate2(loc, name, ft, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  herr_t rc = d >= 0 && n > 0 ? H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) : d >= 0 ? 0 : -1;
  if (d >= 0) {
    if (asws_h5AttrStr(d, "units", units) != 0) rc = -1;
    if (asws_h5AttrStr(d, "long_name", long_name) != 0) rc = -1;
    H5Dclose(d);
  }
  H5Sclose(sp);
  return rc < 0 ? -1 : 0;
}

void asws_utcNow(char* buf, size_t cap) {
  time_t t = time(NULL);
  struct tm tm;
  gmtime_r(&t, &tm);
  strftime(buf, cap, "%Y-%m-%dT%H:%M:%SZ", &tm);
}
