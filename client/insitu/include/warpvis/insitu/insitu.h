/* The C API of warpvis in-situ publishing, for C and Fortran (iso_c_binding) simulations.
 * See Publisher.h for the behaviour: publish calls copy and return; a background thread sends. */
#ifndef WARPVIS_INSITU_H
#define WARPVIS_INSITU_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct warpvis_publisher warpvis_publisher;

enum { WARPVIS_DROP_OLDEST = 0, WARPVIS_BLOCK = 1 };

/* Return codes of warpvis_publish_step. */
enum { WARPVIS_QUEUED = 0, WARPVIS_QUEUED_DROPPED_OLDEST = 1, WARPVIS_DROPPED_TIMEOUT = 2, WARPVIS_ERROR = -1 };

typedef struct warpvis_publisher_stats {
  unsigned long long published, sent, dropped_oldest, dropped_timeout, refused, connects;
  unsigned long long queued;
  int connected;
} warpvis_publisher_stats;

/* url "ws://HOST:PORT"; dataset: shown as live/DATASET. NULL on a bad argument. */
warpvis_publisher* warpvis_publisher_create(const char* url, const char* dataset, int queue_steps, int policy,
                                            int block_timeout_ms);
/* A parallel simulation's publisher: this process is rank `rank` of `ranks` (MPI_Comm_rank and
   MPI_Comm_size of its communicator) and publishes its own zones; the daemon assembles the grid
   and each step from every rank's part. NULL on bad arguments. */
warpvis_publisher* warpvis_publisher_create_rank(const char* url, const char* dataset, int rank, int ranks,
                                                 int queue_steps, int policy, int block_timeout_ms);
/* One zone: ni*nj*nk node coordinates in separate arrays, i fastest. 0 or WARPVIS_ERROR. */
int warpvis_publish_grid(warpvis_publisher* p, const char* zone, int ni, int nj, int nk, const double* x,
                         const double* y, const double* z);
/* count values (the grid's nodes). One of the return codes above. */
int warpvis_publish_step(warpvis_publisher* p, double time, const char* field, const float* values, long long count);
/* 1 when everything queued was sent within timeout_ms, else 0. */
int warpvis_publisher_flush(warpvis_publisher* p, int timeout_ms);
void warpvis_publisher_get_stats(const warpvis_publisher* p, warpvis_publisher_stats* out);
/* The last error (connection, refusal, bad argument); "" when none. Valid until the next call. */
const char* warpvis_publisher_last_error(warpvis_publisher* p);
void warpvis_publisher_destroy(warpvis_publisher* p);

#ifdef __cplusplus
}
#endif

#endif
