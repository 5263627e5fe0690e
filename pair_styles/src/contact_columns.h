/* -*- c++ -*- ----------------------------------------------------------
   tropdem — the per-contact values of pair_style granular/tropdem: the extra values of
   single(), columns 3.. of compute contact/local (after id1 id2) and of the contact dump.
   This table is the one source of their order, names and units: the pair fills them by
   these indices, compute contact/phases reads them by name, and tests/plugin/test_layouts.py checks
   the decks' contact dump names (cnames, decks/common/system.in), postprocess/tropdem_post/contacts.py,
   the tests and the
   manual pages (pair_granular_tropdem.md, compute_contact_local.md) against it.
   Forces and moments act on atom 1 (i), the branch vector is x_1 − x_2 (minimum image).
------------------------------------------------------------------------- */
#ifndef TROPDEM_CONTACT_COLUMNS_H
#define TROPDEM_CONTACT_COLUMNS_H

namespace tropdem {

// index of each value (0-based; the manual's p = index + 1)
enum ContactColumn {
  COL_PHASE = 0,
  COL_GAP,
  COL_FN,
  COL_FA,
  COL_FTX,
  COL_FTY,
  COL_FTZ,
  COL_FT,
  COL_MRX,
  COL_MRY,
  COL_MRZ,
  COL_MR,
  COL_SLIDE,
  COL_RSLIP,
  COL_FX,
  COL_FY,
  COL_FZ,
  COL_DX,
  COL_DY,
  COL_DZ,
  NCONTACT_COLUMNS
};

struct ContactColumnInfo {
  const char *name;    // column name in the contact dump
  const char *unit;    // SI unit ("–": none)
  const char *meaning;
};

// one line per value, in the order of ContactColumn (a static_assert checks the count)
inline constexpr ContactColumnInfo CONTACT_COLUMNS[] = {
    {"phase", "–", "phase: 0 no interaction, 1 coarse, 2 fine"},
    {"gap", "m", "gap g (negative = overlap)"},
    {"fn", "N", "linear normal force f_n (≥ 0)"},
    {"fa", "N", "attraction F_a"},
    {"ftx", "N", "tangential force on atom 1, x"},
    {"fty", "N", "tangential force on atom 1, y"},
    {"ftz", "N", "tangential force on atom 1, z"},
    {"ft", "N", "magnitude of the tangential force"},
    {"mrx", "N m", "rolling moment on atom 1, x"},
    {"mry", "N m", "rolling moment on atom 1, y"},
    {"mrz", "N m", "rolling moment on atom 1, z"},
    {"mr", "N m", "magnitude of the rolling moment"},
    {"slide", "–", "sliding flag (f_s at the Coulomb cap)"},
    {"rslip", "–", "rolling-slip flag (M_r at the rolling cap)"},
    {"fx", "N", "total contact force on atom 1, x"},
    {"fy", "N", "total contact force on atom 1, y"},
    {"fz", "N", "total contact force on atom 1, z"},
    {"dx", "m", "branch vector x_1 − x_2, x"},
    {"dy", "m", "branch vector x_1 − x_2, y"},
    {"dz", "m", "branch vector x_1 − x_2, z"},
};
static_assert(sizeof(CONTACT_COLUMNS) / sizeof(CONTACT_COLUMNS[0]) == NCONTACT_COLUMNS,
              "one CONTACT_COLUMNS entry per ContactColumn");

}    // namespace tropdem

#endif
