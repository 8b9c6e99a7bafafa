// fixtures.c: the fixtures that use Criterion (fixtures.h).
#include "fixtures.h"

#include <criterion/criterion.h>
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void fixture_loadModel(aswModel* m, const char* name) {
  char path[1024];
  snprintf(path, sizeof(path), "%s/%s", fixture_modelsDir(), name);
  aswError err;
  memset(&err, 0, sizeof(err));
  aswStatus st = asw_loadModel(m, path, &err);
  cr_assert_eq(st, ASW_OK, "loading %s failed: %s", path, err.msg);
}

int fixture_corpus(const char* rel, int min, fixtureCorpusCheck check) {
  char dir[1024], list[1100];
  fixture_path(dir, sizeof(dir), rel);
  snprintf(list, sizeof(list), "%s/EXPECTED", dir);
  size_t len;
  char* text = fixture_readAll(list, &len);
  cr_assert(text != NULL, "cannot read %s", list);
  char names[128][64];
  int nfiles = 0;
  char* save = NULL;
  for (char* line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    if (line[0] == '#' || line[0] == '\0') continue;
    char* sp = strpbrk(line, " \t");
    cr_assert(sp != NULL, "EXPECTED line without a message: '%s'", line);
    *sp = '\0';
    const char* want = sp + 1;
    while (*want == ' ' || *want == '\t')
      want++;
    cr_assert(nfiles < 128 && strlen(line) < 64);
    snprintf(names[nfiles++], 64, "%s", line);
    char path[1200];
    snprintf(path, sizeof(path), "%s/%s", dir, line);
    check(path, line, want);
  }
  free(text);
  cr_expect(nfiles >= min, "%s: only %d malformed files, want at least %d", rel, nfiles, min);

  // Every *.yaml in the directory is listed.
  DIR* d = opendir(dir);
  cr_assert(d != NULL);
  struct dirent* e;
  while ((e = readdir(d)) != NULL) {
    size_t k = strlen(e->d_name);
    if (k < 5 || strcmp(e->d_name + k - 5, ".yaml") != 0) continue;
    int listed = 0;
    for (int i = 0; i < nfiles; i++)
      listed |= strcmp(names[i], e->d_name) == 0;
    cr_expect(listed, "%s is not listed in EXPECTED", e->d_name);
  }
  closedir(d);
  return nfiles;
}

void fixture_expectWhere(const char* where, const char* path, const char* want, const char* name) {
  int l, c;
  if (sscanf(want, ":%d:%d:", &l, &c) != 2) return;
  char w[1300];
  snprintf(w, sizeof(w), "%s:%d:%d", path, l, c);
  cr_expect_str_eq(where, w, "%s: where", name);
}
