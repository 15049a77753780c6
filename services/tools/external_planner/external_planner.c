/*
 * An external planner: the worked example of docs/extending.md. It is written against a second
 * DDS implementation (Eclipse Cyclone DDS, its C API) and the project's IDL (compiled by
 * Cyclone's idlc), and shares no code with the project. It plans every session whose strategy
 * is "external" with a simple rule: each person is sent to the nearest cell nobody has measured
 * yet (Chebyshev steps, ties to the lowest row then column), one step at a time, and every
 * reading is answered by a goal that names it.
 *
 *   bionic-external-planner [--domain N] [--localhost]
 *
 * --domain defaults to BIONIC_DOMAIN_ID (else 0); --localhost keeps DDS on 127.0.0.1 with
 * unicast discovery, as the project's tests and `bionic demo` do (BIONIC_DDS_LOCALHOST=1).
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <dds/dds.h>

#include "AgentState.h"
#include "GoalAssignment.h"
#include "Measurement.h"
#include "SessionConfig.h"

enum { kMaxSessions = 64, kMaxAgents = 256, kMaxId = 64, kBatch = 64, kGoalsKept = 1024 };

struct agent {
  char id[kMaxId + 1];
  int col, row; /* where it stands (−1: unknown) */
  int goal_col, goal_row;
  int has_goal;
  uint64_t seq;      /* of the last goal sent */
  uint32_t answered; /* highest agent_seq answered */
  uint32_t readings;
};

struct session {
  char id[kMaxId + 1];
  int used;
  uint32_t width, height, budget;
  double cell_size_m;
  unsigned char *blocked, *measured;
  struct agent agents[kMaxAgents];
  int agent_count;
};

static struct session sessions[kMaxSessions];
static volatile sig_atomic_t stop_requested = 0;

static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static int64_t now_ms(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

static struct session* find_session(const char* id) {
  for (int i = 0; i < kMaxSessions; ++i) {
    if (sessions[i].used && strcmp(sessions[i].id, id) == 0) return &sessions[i];
  }
  return NULL;
}

static void drop_session(struct session* s) {
  free(s->blocked);
  free(s->measured);
  memset(s, 0, sizeof *s);
}

static struct agent* find_agent(struct session* s, const char* id, int create) {
  for (int i = 0; i < s->agent_count; ++i) {
    if (strcmp(s->agents[i].id, id) == 0) return &s->agents[i];
  }
  if (!create || s->agent_count == kMaxAgents || strlen(id) > kMaxId) return NULL;
  struct agent* a = &s->agents[s->agent_count++];
  memset(a, 0, sizeof *a);
  strcpy(a->id, id);
  a->col = a->row = -1;
  return a;
}

static int free_cell(const struct session* s, int col, int row) {
  return col >= 0 && row >= 0 && (uint32_t)col < s->width && (uint32_t)row < s->height &&
         !s->blocked[(size_t)row * s->width + (size_t)col];
}

static int chebyshev(int c0, int r0, int c1, int r1) {
  const int dc = abs(c0 - c1), dr = abs(r0 - r1);
  return dc > dr ? dc : dr;
}

/* A session is ours while its strategy is "external"; any other config or a dispose drops it. */
static void on_config(const bionic_msg_SessionConfig* c, int valid) {
  struct session* s = find_session(c->session_id);
  const int ours = valid && c->active && strcmp(c->strategy, "external") == 0 &&
                   c->width_cells > 0 && c->height_cells > 0 &&
                   (size_t)c->width_cells * c->height_cells <= 1000000;
  if (!ours) {
    if (s != NULL) drop_session(s);
    return;
  }
  const size_t cells = (size_t)c->width_cells * c->height_cells;
  if (s != NULL && (s->width != c->width_cells || s->height != c->height_cells)) {
    drop_session(s);
    s = NULL;
  }
  if (s == NULL) {
    for (int i = 0; i < kMaxSessions && s == NULL; ++i) {
      if (!sessions[i].used) s = &sessions[i];
    }
    if (s == NULL || strlen(c->session_id) > kMaxId) return;
    s->used = 1;
    strcpy(s->id, c->session_id);
    s->width = c->width_cells;
    s->height = c->height_cells;
    s->blocked = calloc(cells, 1);
    s->measured = calloc(cells, 1);
    if (s->blocked == NULL || s->measured == NULL) {
      drop_session(s);
      return;
    }
    printf("planning session %s (%u x %u cells)\n", s->id, s->width, s->height);
    fflush(stdout);
  }
  s->budget = c->reading_budget;
  s->cell_size_m = c->cell_size_m;
  for (size_t g = 0; g < cells; ++g) {
    s->blocked[g] = c->obstacles._length == cells ? c->obstacles._buffer[g] != 0 : 0;
  }
}

/* The nearest free cell nobody measured and no one else holds as a goal, not `from` itself. */
static void choose_goal(const struct session* s, const struct agent* self, int* col, int* row) {
  int best = -1;
  *col = self->col;
  *row = self->row;
  for (uint32_t r = 0; r < s->height; ++r) {
    for (uint32_t c = 0; c < s->width; ++c) {
      const size_t g = (size_t)r * s->width + c;
      if (s->blocked[g] || s->measured[g] || ((int)c == self->col && (int)r == self->row)) continue;
      int taken = 0;
      for (int i = 0; i < s->agent_count; ++i) {
        const struct agent* o = &s->agents[i];
        if (o != self && o->has_goal && o->goal_col == (int)c && o->goal_row == (int)r) taken = 1;
      }
      const int d = chebyshev(self->col, self->row, (int)c, (int)r);
      if (!taken && (best < 0 || d < best)) {
        best = d;
        *col = (int)c;
        *row = (int)r;
      }
    }
  }
}

/* Plans `a` from where it stands and publishes the goal, answering `reading` (may be ""). */
static void send_goal(dds_entity_t writer, struct session* s, struct agent* a, const char* reading,
                      uint32_t reading_seq) {
  int goal_col, goal_row;
  choose_goal(s, a, &goal_col, &goal_row);
  /* One step: the free neighbour nearest the goal (8-neighbour moves). */
  int next_col = a->col, next_row = a->row, next_d = chebyshev(a->col, a->row, goal_col, goal_row);
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const int c = a->col + dc, r = a->row + dr;
      if ((dc || dr) && free_cell(s, c, r) && chebyshev(c, r, goal_col, goal_row) < next_d) {
        next_d = chebyshev(c, r, goal_col, goal_row);
        next_col = c;
        next_row = r;
      }
    }
  }
  bionic_msg_GridCell route[2] = {{next_col, next_row}, {goal_col, goal_row}};
  const int64_t now = now_ms();
  a->seq = (uint64_t)now > a->seq ? (uint64_t)now : a->seq + 1; /* rises across restarts too */
  a->goal_col = goal_col;
  a->goal_row = goal_row;
  a->has_goal = 1;
  bionic_msg_GoalAssignment goal;
  memset(&goal, 0, sizeof goal);
  goal.session_id = s->id;
  goal.agent_id = a->id;
  goal.seq = a->seq;
  goal.for_measurement_id = (char*)reading;
  goal.for_agent_seq = reading_seq;
  goal.issued_unix_ms = now;
  goal.legacy_strategy = bionic_msg_LEGACY_STRATEGY_NAMED;
  goal.strategy = "external";
  goal.waypoint.col = next_col;
  goal.waypoint.row = next_row;
  goal.goal.col = goal_col;
  goal.goal.row = goal_row;
  /* WGS84 of the cells left at 0: the gateway fills them in from the session's grid. */
  goal.route._buffer = route;
  goal.route._length = goal.route._maximum = (next_col == goal_col && next_row == goal_row) ? 1 : 2;
  goal.finished = s->budget > 0 && a->readings >= s->budget;
  const dds_return_t rc = dds_write(writer, &goal);
  if (rc != DDS_RETCODE_OK) fprintf(stderr, "writing a goal: %s\n", dds_strretcode(rc));
}

static void on_state(dds_entity_t writer, const bionic_msg_AgentState* st) {
  struct session* s = find_session(st->session_id);
  if (s == NULL || st->status != bionic_msg_AGENT_ACTIVE) return;
  struct agent* a = find_agent(s, st->agent_id, 1);
  if (a == NULL || !free_cell(s, st->position.col, st->position.row)) return;
  a->col = st->position.col;
  a->row = st->position.row;
  if (!a->has_goal && a->readings == 0) send_goal(writer, s, a, "", 0); /* a first goal */
}

static void on_reading(dds_entity_t writer, const bionic_msg_Measurement* m) {
  struct session* s = find_session(m->session_id);
  if (s == NULL || !free_cell(s, m->position.col, m->position.row)) return;
  s->measured[(size_t)m->position.row * s->width + (size_t)m->position.col] = 1;
  struct agent* a = find_agent(s, m->agent_id, 1);
  if (a == NULL || m->agent_seq <= a->answered) return; /* answered before (a resent sample) */
  a->answered = m->agent_seq;
  ++a->readings;
  a->col = m->position.col;
  a->row = m->position.row;
  send_goal(writer, s, a, m->measurement_id, m->agent_seq);
}

static dds_qos_t* topic_qos(int32_t depth) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, depth);
  /* Fast DDS 2.9 speaks XCDR1 only. */
  dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos, 1, &xcdr1);
  return qos;
}

static dds_entity_t reader_of(dds_entity_t participant, const dds_topic_descriptor_t* type,
                              const char* name) {
  const dds_entity_t topic = dds_create_topic(participant, type, name, NULL, NULL);
  if (topic < 0) return topic;
  dds_qos_t* qos = topic_qos(1);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  return reader;
}

/* Takes what `reader` holds and hands each sample to `handle`. */
static void drain(dds_entity_t reader, void (*handle)(dds_entity_t, const void*, int),
                  dds_entity_t writer) {
  void* samples[kBatch] = {NULL};
  dds_sample_info_t infos[kBatch];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) handle(writer, samples[i], infos[i].valid_data);
    dds_return_loan(reader, samples, n);
  }
}

static void handle_config(dds_entity_t writer, const void* sample, int valid) {
  (void)writer;
  on_config(sample, valid);
}
static void handle_state(dds_entity_t writer, const void* sample, int valid) {
  if (valid) on_state(writer, sample);
}
static void handle_reading(dds_entity_t writer, const void* sample, int valid) {
  if (valid) on_reading(writer, sample);
}

/* 127.0.0.1 only, no multicast, unicast discovery of the participants on this host. */
static const char kLocalhostConfig[] =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>31</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>";

int main(int argc, char** argv) {
  long domain = getenv("BIONIC_DOMAIN_ID") ? strtol(getenv("BIONIC_DOMAIN_ID"), NULL, 10) : 0;
  int localhost =
      getenv("BIONIC_DDS_LOCALHOST") && strcmp(getenv("BIONIC_DDS_LOCALHOST"), "1") == 0;
  for (int i = 1; i < argc; ++i) {
    if (strcmp(argv[i], "--domain") == 0 && i + 1 < argc) {
      domain = strtol(argv[++i], NULL, 10);
    } else if (strcmp(argv[i], "--localhost") == 0) {
      localhost = 1;
    } else {
      fprintf(stderr, "usage: %s [--domain N] [--localhost]\n", argv[0]);
      return 2;
    }
  }
  if (domain < 0 || domain > 232) {
    fprintf(stderr, "the domain id must be in [0, 232]\n");
    return 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  if (localhost) {
    const dds_entity_t d = dds_create_domain((dds_domainid_t)domain, kLocalhostConfig);
    if (d < 0) {
      fprintf(stderr, "creating the domain: %s\n", dds_strretcode(d));
      return 1;
    }
  }
  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "creating the participant: %s\n", dds_strretcode(participant));
    return 1;
  }
  const dds_entity_t configs =
      reader_of(participant, &bionic_msg_SessionConfig_desc, "bionic/SessionConfig");
  const dds_entity_t states =
      reader_of(participant, &bionic_msg_AgentState_desc, "bionic/AgentState");
  const dds_entity_t readings =
      reader_of(participant, &bionic_msg_Measurement_desc, "bionic/Measurement");
  const dds_entity_t goal_topic = dds_create_topic(participant, &bionic_msg_GoalAssignment_desc,
                                                   "bionic/GoalAssignment", NULL, NULL);
  /* Each person's goals are kept, so a reader that matches late (a restarted recorder) still
     gets every one; readers of the project keep only the newest. */
  dds_qos_t* qos = topic_qos(kGoalsKept);
  /* Cyclone gives late joiners what the durability service keeps (1 by default), not the
     writer's history. */
  dds_qset_durability_service(qos, 0, DDS_HISTORY_KEEP_LAST, kGoalsKept, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  const dds_entity_t goals = dds_create_writer(participant, goal_topic, qos, NULL);
  dds_delete_qos(qos);
  if (configs < 0 || states < 0 || readings < 0 || goals < 0) {
    fprintf(stderr, "creating the readers and the writer failed\n");
    dds_delete(participant);
    return 1;
  }
  printf("planning the sessions whose strategy is external, on domain %ld\n", domain);
  fflush(stdout);
  while (!stop_requested) {
    /* Configs first, so that a session's first states and readings find it. */
    drain(configs, handle_config, goals);
    drain(states, handle_state, goals);
    drain(readings, handle_reading, goals);
    dds_sleepfor(DDS_MSECS(20));
  }
  dds_delete(participant);
  for (int i = 0; i < kMaxSessions; ++i) {
    if (sessions[i].used) drop_session(&sessions[i]);
  }
  return 0;
}
