# Install/uninstall the BONDGRAN package in LAMMPS (traditional make build):
#   cd <lammps>/src && make yes-bondgran   (or make no-bondgran)
# mode = 0/1/2 for uninstall/install/update;
# mode = host-files: print the files of this package that the host LAMMPS ships
#   itself (used by scripts/bondgran-in-tree.sh for CMake builds)
# SPDX-License-Identifier: GPL-2.0-only

mode=$1

# enforce using portable C locale
LC_ALL=C
export LC_ALL

# A file of this package that another package of this LAMMPS also has: the same
# style, class and file name (fix damping/cundall, in the GRANULAR package of
# newer versions; bondgran_styles.h marks it for the run-time registrations).
# It is never installed, and never removes or overwrites the other package's
# file of that name in src/. Prints the other package's name. Packages are the
# directories of src/ named in capitals (GRANULAR, EXTRA-FIX; not the build
# directories Obj_*, which hold copies of every installed file).
pkg=`basename "$PWD"`
host_package () {
  for other in ../[A-Z]*/$1; do
    test -f "$other" || continue
    dir=`dirname "$other"`
    dir=`basename "$dir"`
    case "$dir" in
      "$pkg"|*[a-z_]*) continue ;;
    esac
    echo "$dir"
    return 0
  done
  return 1
}

if (test "$mode" = host-files) then
  for file in *.cpp *.h; do
    test -f ${file} || continue
    if (host_package ${file} > /dev/null) then
      echo ${file}
    fi
  done
  exit 0
fi

# arg1 = file
action () {
  if (test $mode = 0) then
    rm -f ../$1
  elif (! cmp -s $1 ../$1) then
    cp $1 ..
    if (test $mode = 2) then
      echo "  updating src/$1"
    fi
  fi
}

for file in *.cpp *.h; do
  test -f ${file} || continue
  other=`host_package ${file}`
  if (test -n "$other") then
    if (test $mode = 1) then
      echo "  BONDGRAN: this LAMMPS has its own ${file} (package $other);"
      echo "            BONDGRAN's is not installed: make yes-`echo $other | tr A-Z a-z` to use it"
    fi
    continue
  fi
  action ${file}
done
