/* SPDX-License-Identifier: LGPL-2.1-or-later
 *
 * A deterministic synthetic 3D scene seen by two pinhole cameras, with its
 * ground truth: a textured wall behind and textured human figures in front.
 * The picture depends only on the time and the parameters, so two renderers
 * (left and right) stay in sync anywhere.  No GStreamer types.
 */

#ifndef RELDISP_SCENE_H
#define RELDISP_SCENE_H

#include <stdint.h>

#include "reldisp-core.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum
{
  /* Walks back and forth between 0.7 m and 1.7 m at constant speed, arms
   * swinging (the paper's first experiment). */
  RELDISP_SCENARIO_WALK = 0,
  /* Stands at 1 m and turns the shoulders about +-50 degrees (second). */
  RELDISP_SCENARIO_ROTATE,
  /* Stands at a fixed distance waving one arm (third). */
  RELDISP_SCENARIO_STAND,
  /* Two figures at different depths moving independently. */
  RELDISP_SCENARIO_TWO,
  /* Two figures at 1.6 m and 3.2 m walking sideways in opposite
   * directions: the far one passes behind the near one. */
  RELDISP_SCENARIO_CROSS,
  /* One figure walking sideways across the view at 2 m, 0.8 m/s, back and
   * forth between 0.6 m left and right of the centre, arms swinging: what
   * free-running cameras read as depth. */
  RELDISP_SCENARIO_SIDEWAYS,
  /* One figure standing motionless at the stand distance: nothing moves,
   * so every report is false (noise, compression, flicker). */
  RELDISP_SCENARIO_STILL,
  /* A plaza: six figures at 1.5 m to 7 m walking in different directions
   * and one at 8 m standing, waving an arm, entering and leaving the views (one camera sees them first), passing
   * behind one another, each casting a shadow on a textured floor, and a
   * long thin tape fluttering across the picture at 3.5 m. */
  RELDISP_SCENARIO_CROWD
} ReldispScenario;

#define RELDISP_SCENE_MAX_FIGURES 8

typedef struct
{
  ReldispScenario scenario;
  double baseline;              /* metres between the cameras, > 0 */
  double hfov;                  /* degrees, (0, 170] */
  double convergence;           /* toe-in between the optical axes, degrees */
  double vertical_shift;        /* right view moved down by this many px */
  double distance;              /* metres, the stand scenario's distance */
  double noise;                 /* sensor noise sigma, grey levels */
  double flicker;               /* global brightness change, 0..1 */
  /* Per camera differences: this view's brightness as a multiple of the
   * scene's (exposure or gain), and its lens's softness, the sigma (px) of
   * a Gaussian blur; 1 and 0 render the scene as it is. */
  double gain;
  double blur;
  /* Radial lens distortion (Brown-Conrady k1, in coordinates normalised by
   * the focal length; negative: barrel).  The truth stays that of the ideal
   * pinhole camera. */
  double distortion;
} ReldispSceneParams;

typedef struct
{
  double depth;                 /* metres from the cameras' baseline */
  /* Image disparity (left x - right x, px) of the figure's centre and of
   * its left-most and right-most points as the left camera sees them
   * (those of its shadow where the shadow reaches further). */
  double disparity;
  double leftmost_disparity;
  double rightmost_disparity;
  double leftmost_depth;
  double rightmost_depth;
  /* Image x of the left-most and right-most points in each view. */
  double leftmost_x[2];
  double rightmost_x[2];
  /* The figure's own number, 1 up, the same in every frame. */
  int id;
  /* Left to right, the figure and its shadow lie wholly inside both views
   * (it may be cut at the top or bottom). */
  int within_both_views;
  /* A nearer figure overlaps it in either view. */
  int occluded;
} ReldispFigureTruth;

typedef struct
{
  int n_figures;
  ReldispFigureTruth figures[RELDISP_SCENE_MAX_FIGURES];
  double brightness;            /* the global gain applied this frame */
  /* The disparity of a moving thing that is no figure (the crowd's tape);
   * 0 when there is none. */
  double band_disparity;
} ReldispSceneTruth;

typedef struct _ReldispScene ReldispScene;

RELDISP_CORE_API void reldisp_scene_params_init_defaults (ReldispSceneParams *
    params);

RELDISP_CORE_API ReldispScene *reldisp_scene_new (const ReldispSceneParams *
    params, const char **error_message);

RELDISP_CORE_API void reldisp_scene_free (ReldispScene * scene);

/* Renders one view at time t (seconds) into an 8-bit luma plane.
 * surface, when not NULL, receives per pixel 0 for the wall and 1 + figure
 * index for a figure (for colouring). */
RELDISP_CORE_API ReldispStatus reldisp_scene_render (ReldispScene * scene,
    ReldispCamera view, double t, int width, int height, uint8_t * luma,
    int luma_stride, uint8_t * surface, int surface_stride);

RELDISP_CORE_API ReldispStatus reldisp_scene_truth (ReldispScene * scene,
    double t, int width, int height, ReldispSceneTruth * truth);

/* The focal length in pixels for a frame width (from hfov). */
RELDISP_CORE_API double reldisp_scene_focal_length (const ReldispScene *
    scene, int width);

RELDISP_CORE_API const char *reldisp_scene_last_error (const ReldispScene *
    scene);

#ifdef __cplusplus
}
#endif

#endif /* RELDISP_SCENE_H */
