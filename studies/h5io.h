// h5io.h: the HDF5 files of a run (docs/hdf5.md): shards, the results index, the packed file.
//
// Internal to studies/. Only one thread calls these functions at any time (the writer thread
// while cases run, the main thread before and after).
#ifndef ASW_H5IO_H
#define ASW_H5IO_H

#include <hdf5.h>

#include "study.h"

// What the results index records about the run (root attributes).
typedef struct aswsProv_ {
  int64_t shard_cases, nshards;
  int64_t done, failed;
  int threads;
  const char* state;         // "running", "interrupted", "complete"
  const char* command_line;
  char started_utc[32], finished_utc[32];
  const char* sessions;      // session lines (JSON), '\n'-separated; may be NULL
} aswsProv;

// Silence HDF5's own error printing (messages come from h5_lastError).
void asws_h5Quiet(void);

// The compressed chunks of a shard's filtered datasets (shuffle + deflate, byte for byte what
// HDF5's own filters would write), made by asws_h5PackShard. It calls no HDF5 function, so a
// worker thread can do it and the writer only stores the chunks (H5Dwrite_chunk): the
// compression, most of a shard's writing cost, then leaves the writer thread.
typedef struct aswsPackedChunk_ {
  int out;        // output index
  hsize_t row0;   // first case of the chunk
  size_t off, n;  // bytes in aswsPacked.buf
} aswsPackedChunk;

typedef struct aswsPacked_ {
  int count;                // cases of the shard it was made for
  unsigned char* buf;       // the compressed chunks
  aswsPackedChunk* chunk;
  int nchunk;
} aswsPacked;

// Pack the filtered datasets of count records recs. 0, or -1 when out of memory (pk is then
// empty and the writer compresses as usual). Free with asws_h5PackFree.
int asws_h5PackShard(const aswsStudy* s, const aswsRecord* layout, int count,
                     const unsigned char* recs, aswsPacked* pk);
void asws_h5PackFree(aswsPacked* pk);

// Write shard `shard` (cases first .. first+count-1, records recs[count]) into
// dir/shards/shard_NNNNNN.h5: written to a .tmp name, fsynced, renamed, directory fsynced.
// complete = every case of the shard has a status. pk (nullable): the chunks of its filtered
// datasets, packed from these very records. Returns 0 or fills msg and returns -1.
int asws_h5WriteShard(const aswsStudy* s, const aswsRecord* layout, const char* dir,
                      int64_t shard, int64_t first, int count, const unsigned char* recs,
                      int complete, const aswsPacked* pk, char* msg, size_t cap);

// Read a published shard back into recs[count] (records laid out by `layout`). Checks the
// shard's attributes against the study (sha, first case, count). Returns 0, or -1 (msg).
int asws_h5ReadShard(const aswsStudy* s, const aswsRecord* layout, const char* path,
                     int64_t first, int count, unsigned char* recs, char* msg, size_t cap);

// Status of each case of a published shard (status[count]) and its `complete` attribute.
int asws_h5ShardStatus(const char* path, int count, uint8_t* status, int* complete, char* sha,
                       size_t sha_cap, char* msg, size_t cap);

// Build the results index dir/results.h5 (virtual datasets over the shards; atomically
// replaced), or, with pack_path, one self-contained file holding the data.
int asws_h5BuildResults(const aswsStudy* s, const aswsRecord* layout, const char* dir,
                        const aswsProv* prov, const char* pack_path, char* msg, size_t cap);

// Shard file name (relative to the run directory).
void asws_shardName(char* buf, size_t cap, int64_t shard);

// fsync a file (or a directory) by path; 0 on success.
int asws_fsyncPath(const char* path);

// Fill a record with the fill values (not run: status 0, NaN floats, -1 indices).
void asws_recordClear(const aswsStudy* s, aswsRecord* r, unsigned char* rec);

#endif  // ASW_H5IO_H
