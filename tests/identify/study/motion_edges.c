/* motion_edges.c - study program (`make study`): flight228,
 * worst per-window (one period) amplitude and phase error of y_c and psi
 * against the truth as a function of the distance from the nearest lateral
 * segment edge, over seeds, through ident_motion_compute with unreliable_s = 0.
 * Built by `make study` (and `make tests`) as build/study/motion_edges. Usage:
 * motion_edges FC NSEEDS CUT [AR_ORDER_S [FIT_S [start|end]]]: CUT > 0 cuts
 * every accelerometer for 0.01 s there (0: only the clip at 18 s). */
#include "tests/identify/motion_fixture.h"
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
/* flight228: worst per-window error vs distance from the nearest segment edge, over seeds */
int main(int argc, char **argv){
 double fc = strtod(argv[1], NULL); int nseeds = (int)strtol(argv[2], NULL, 10); double cut = strtod(argv[3], NULL); /* 0: no cut (only the clip edge) */
 double bins[] = {0.05,0.1,0.15,0.2,0.25,0.3,0.4,0.6,100}; enum{NB=9}; double wa[NB]={0}, wp[NB]={0}; int cnt[NB]={0};
 for (int seed = 0; seed < nseeds; seed++) {
 mfx f; mfx_make(&f, "flight228", seed, 1);
 const char *acc[] = {"ACC_JD_X", "ACC_JD_Y", "ACC_WI_X", "ACC_WO_X"};
 if (cut > 0) for (int k=0;k<4;k++) mfx_nan(&f, acc[k], cut, cut+0.01);
 ident_motion m; ident_motion_init(&m); char err[1024]; ident_motion_params p; ident_motion_params_init(&p); p.unreliable_s = 0; p.highpass_hz = fc;
 if (argc > 4) p.ar_order_s = strtod(argv[4], NULL);
 if (argc > 5) p.ar_fit_s = strtod(argv[5], NULL);
 if (ident_motion_compute(&f.rec,&f.gear,&p,&m,err,sizeof err)) { puts(err); return 1; }
 /* segment edges of lateral */
 double edges[16]; int ne = 0;
 for (size_t i = 1; i < m.n; i++) if (((m.valid[i]^m.valid[i-1]) & IDENT_MOTION_LATERAL) && ne < 16) edges[ne++] = m.t_s[i];
 for (double t = 16.0; t < 17.6; t += 0.005) {
   double per = 1.0 / testdata_event_frequency(&f.scn, t);
   size_t i0 = mfx_index(&m, t), i1 = mfx_index(&m, t + per); int all = 1;
   for (size_t i = i0; i <= i1; i++) all &= (m.valid[i] & IDENT_MOTION_CONTACT) && (m.valid[i] & IDENT_MOTION_YAW);
   if (!all) continue;
   if (argc > 6 && cut > 0 && ((argv[6][0] == 's') != (t > cut))) continue;
   double d = 100; for (int e = 0; e < ne; e++) d = fmin(d, fmin(fabs(t - edges[e]), fabs(t + per - edges[e])));
   mfx_fit r; mfx_compare(&f, &m, t, t + per, &r);
   int b = 0; while (d > bins[b]) b++;
   cnt[b]++;
   wa[b] = fmax(wa[b], fmax(fabs(r.amp_yc-1), fabs(r.amp_psi-1))); wp[b] = fmax(wp[b], fmax(fmax(fabs(r.ph_yc), fabs(r.ph_psi)), fabs(r.xi_err_deg)));
 }
 ident_motion_release(&m); mfx_release(&f); }
 printf("fc %.1f cut %.2f:", fc, cut); for (int b = 0; b < NB; b++) if (cnt[b]) printf(" <=%.2f: %.2f%%/%.2f(%d)", bins[b], 100*wa[b], wp[b], cnt[b]); printf("\n");
 return 0; }
