/* The LAMMPS plugin ABI (PLUGIN package), declared here because lammpsplugin.h is not among
   the headers LAMMPS installs. Layout and calling convention must match LAMMPS' own
   src/PLUGIN/lammpsplugin.h: a version string, style kind, style name, info, author, a factory
   (one argument for pair/command styles, three for fix/compute) and the dlopen handle. */
#ifndef TROPDEM_PLUGIN_ABI_H
#define TROPDEM_PLUGIN_ABI_H

extern "C" {
typedef void *(lammpsplugin_factory1)(void *);
typedef void *(lammpsplugin_factory2)(void *, int, char **);

typedef struct {
  const char *version;
  const char *style;
  const char *name;
  const char *info;
  const char *author;
  union {
    lammpsplugin_factory1 *v1;
    lammpsplugin_factory2 *v2;
  } creator;
  void *handle;
} lammpsplugin_t;

typedef void (*lammpsplugin_regfunc)(lammpsplugin_t *, void *);
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif
