// md2tool library, core: the rules of Quake 2 content that are not file access. Which files of a
// folder form a player, where the source ports look for a model's skins and in which order, which
// image is a skin and which a picture, and how a game folder and its PAKs resolve a name. Each is
// a pure function of names, sizes and parsed archives: the caller lists the folder, opens the
// files and archives (md2tool does, inside the roots it allows) and asks these which to use.
// Implemented in lib/src/core/content/ (the standard library, and md2/core.hpp for PakIndex and
// unsafe_path_reason); part of libmd2-core.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace md2 {

struct PakIndex;

// ---------------------------------------------------------------------------------------------
// Names. Quake 2 looks files up ASCII case-insensitively, and a skin name may separate its
// folders with '\' (players\doom\doom.pcx), which the engine reads like '/'.

std::string ascii_lower(std::string_view s);
// A skin name as a game path: every '\' becomes '/'.
std::string game_path(std::string_view skin_name);
// The last component of a game path, and that without its extension (as std::filesystem would
// take them: "a/b.c.pcx" -> "b.c.pcx", "b.c").
std::string_view path_filename(std::string_view path);
std::string_view path_stem(std::string_view path);

// ---------------------------------------------------------------------------------------------
// Images a skin may come in, in md2tool's order of preference: Quake's own .pcx, the formats stb
// decodes (no OpenImageIO start-up), then those only OpenImageIO reads.
inline constexpr std::array<std::string_view, 13> kSkinImageExtensions = {
    ".pcx", ".png", ".tga", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".dds", ".psd", ".webp", ".exr", ".hdr"};
// The extension's place in kSkinImageExtensions (any case); its size for any other file.
std::size_t image_rank(std::string_view filename);
bool is_image_name(std::string_view filename);
// Which of one stem's images (Yohko.pcx, yohko.png) a source port shows: the replacement it
// loads before the .pcx, in q2pro's default r_texture_formats order (png, jpg, tga; Yamagi tries
// tga first), then the .pcx, then the other formats. Lower is preferred.
std::size_t skin_format_rank(std::string_view filename);

// ---------------------------------------------------------------------------------------------
// Player folders (players/NAME/): tris.md2, often weapon.md2, VWeps (w_*.md2, source ports'
// per-weapon models) and attachments (a_*.md2, id's a_grenades), one image per skin (NAME.pcx,
// ctf_b.pcx, ...), *_i icons and weapon.pcx. The engine picks a player's skin by folder and file
// name, not by the names inside the MD2 (which are often stale).

// weapon.md2, w_*.md2 or a_*.md2 (any case): a batch converts them with the body.
bool is_player_part(std::string_view filename);

// A player folder's files, as indices into the file names it was given.
struct PlayerFiles {
  std::optional<uint32_t> weapon;       // weapon.md2
  std::vector<uint32_t> vweps;          // w_*.md2 and a_*.md2, in the order given
  std::vector<uint32_t> skins;          // every skin image but icons and weapon skins; one per stem
  std::vector<uint32_t> icons;          // *_i images
  std::optional<uint32_t> weapon_skin;  // weapon.* (the best by image_rank)
  std::vector<uint32_t> vwep_skins;     // images named like a VWep or attachment (w_railgun.pcx)
  std::vector<uint32_t> left_out;       // other formats (and letter cases) of a skin's stem
};
// The player folder a body belongs to, from the names of the regular files directly in its
// folder (sorted as the caller wants them listed): the body is tris.md2 (any case) in a folder
// that sits in players/ (`in_players`), or holds weapon.md2 or a *_i icon. Nullopt for any other
// model.
std::optional<PlayerFiles> player_files(std::span<const std::string> filenames, std::string_view body_filename,
                                        bool in_players);

// The order of a player's skins, default first: the one that the first of the MD2's skin names to
// match a skin (by file stem, any case) names, else the one named like the folder, else the first
// by name; the rest keep their order. `skin_filenames`
// are PlayerFiles::skins' names; the result indexes them.
std::vector<uint32_t> player_skin_order(std::span<const std::string> skin_filenames,
                                        std::span<const std::string> md2_skin_names, std::string_view folder_name);

// The image a player's weapon model wears: a VWep (w_railgun.md2) its own image (w_railgun.*),
// weapon.md2 and a VWep without one weapon.*. Indexes the folder's file names; nullopt: look up
// the skins the weapon's MD2 names instead.
std::optional<uint32_t> player_weapon_skin(const PlayerFiles& player, std::span<const std::string> filenames,
                                           std::string_view weapon_filename);

// ---------------------------------------------------------------------------------------------
// A model's skins.

// Where to look for one skin name of an MD2, in order; the first place that holds a file wins.
enum class SkinPlace : uint8_t {
  game_folder,      // `path` below the game folder (in its PAKs first: see find_in_paks)
  model_folder,     // `path` relative to the model's own folder
  beside_filename,  // a file named `path` (any case) beside the model
  beside_stem,      // the best image (image_rank) beside the model whose stem is `path`
};
struct SkinCandidate {
  SkinPlace place;
  std::string path;
};
// Empty for a name that is unsafe as a path (unsafe_path_reason): it is refused, never looked up.
std::vector<SkinCandidate> skin_candidates(std::string_view skin_name);

// The best image (by image_rank) among `filenames` whose stem is `stem` (any case).
std::optional<uint32_t> image_by_stem(std::span<const std::string> filenames, std::string_view stem);
// No skin name resolved: an image beside the model named for it (`model_stem`), else the only one
// whose name starts with its stem (faerie2 for faerie; a '_' after the stem marks another part:
// ogros_g_bfg is a weapon's pickup skin, gekk_i an icon), else Quake's skin.*. Never an unrelated
// image.
std::optional<uint32_t> guess_skin(std::span<const std::string> filenames, std::string_view model_stem);
// A variant name for a skin file's stem, unique among `taken`: the stem, else stem_2, stem_3, ...
std::string unique_variant_name(std::string_view stem, std::span<const std::string> taken);

// Whether an image has the shape of the MD2's skin (within 2%): the engines map texcoords by
// skinwidth and skinheight, so a skin may be larger but not of another shape. A player folder's
// image of another shape is a picture (a screenshot, artwork), not a skin. True when the header's
// size is not positive (nothing to compare with).
bool skin_shaped(uint32_t width, uint32_t height, std::array<int32_t, 2> skin_size);
// Which of one stem's images is the skin once their sizes are known: the first by
// skin_format_rank (the ports' order) that has the skin's shape, else the first by that order. A
// picture named like the skin (yohko.jpg, a 270x350 portrait beside the 256x256 Yohko.pcx) never
// displaces it, though q2pro would load the picture in its place. Indexes `filenames`, whose
// `sizes` (width, height) are given alike; 0 when the spans are empty.
uint32_t stem_skin_choice(std::span<const std::string> filenames, std::span<const std::array<uint32_t, 2>> sizes,
                          std::array<int32_t, 2> skin_size);
// The pictures to leave out: those not skin-shaped, but only when some image is. When none is,
// the header's skin size is what is off (the engines stretch any skin over it), and all stay.
std::vector<bool> pictures_to_drop(const std::vector<bool>& shaped);

// ---------------------------------------------------------------------------------------------
// Readmes. A model's .txt of the 1990s has DOS (CRLF) line ends and often bytes above ASCII in
// the code page its editor used: DOS's 437 (box drawing, ASCII-art logos) or Windows-1252 (curly
// quotes, accented letters); newer ones are UTF-8.

enum class TextEncoding : uint8_t { utf8, cp437, windows1252 };
// The length (1..4) of the UTF-8 sequence starting at text[i], or 0 when it is not a valid one
// (a stray continuation byte, a truncated sequence, an overlong two-byte form).
std::size_t utf8_length(std::string_view text, std::size_t i);
// UTF-8 when the bytes are valid UTF-8; else CP437 when box-drawing bytes (0xB0..0xDF)
// outnumber Windows' punctuation and accented letters (0x85, 0x91..0x97, 0xE0..0xFF); else
// Windows-1252.
TextEncoding readme_encoding(std::span<const std::byte> bytes);
// The text as UTF-8 with '\n' line ends (CRLF and a lone CR become '\n'), without a UTF-8 byte
// order mark, and cut at DOS's end-of-file byte (0x1A). Other control bytes are kept.
std::string readme_text(std::span<const std::byte> bytes);

// ---------------------------------------------------------------------------------------------
// Game folders and their PAKs.

// pak*.pak (any case).
bool is_pak_name(std::string_view filename);
// The PAK archives among a game folder's file names, in the order md2tool searches them: by the
// names' bytes, descending. For id's own pak0.pak .. pak9.pak that is id's file system's order
// (the highest-numbered first, pak9 before pak0); names id's does not load (pak10.pak, PAK1.PAK)
// fall where their bytes put them (q2pro sorts them by number, ignoring case). Indexes `filenames`.
std::vector<uint32_t> pak_search_order(std::span<const std::string> filenames);
// A game path in the archives, searched in the order given (pak_search_order's): the first that
// holds it (ASCII case-insensitively), as {archive, entry index}. Nullopt when none does (a game
// folder on disk then looks below itself; a model's own archive has nothing more) or the path is
// unsafe.
struct PakHit {
  uint32_t archive = 0, entry = 0;
};
std::optional<PakHit> find_in_paks(std::span<const PakIndex* const> archives, std::string_view game_path);
// A skin name points at its game folder when the name's folders are the tail of the model's
// folder (models/items/ammo/bullets/mgclip/skin.pcx for a model in .../models/items/ammo/
// bullets/mgclip/): the number of folders to go up from the model's folder, 0 when they do not
// match (or the name is unsafe). `model_folder` is the folder's components, outermost first.
// The caller takes that folder only when it holds game data (pics/ or a pak*.pak): a hostile
// name must not make an arbitrary ancestor a root to read from.
std::size_t skin_name_levels(std::span<const std::string> model_folder, std::string_view skin_name);
// How far above a model md2tool looks for its game folder (baseq2/models/monsters/tank/tris.md2
// is four levels).
inline constexpr int kGameFolderSearchLevels = 8;

}  // namespace md2
