# Install/uninstall the BONDGRAN package in LAMMPS (traditional make build):
#   cd <lammps>/src && make yes-bondgran   (or make no-bondgran)
# mode = 0/1/2 for uninstall/install/update
# SPDX-License-Identifier: GPL-2.0-only

mode=$1

# enforce using portable C locale
LC_ALL=C
export LC_ALL

# LAMMPS versions that ship fix damping/cundall themselves (GRANULAR package) use
# the same style, class and file names: BONDGRAN's copy is then never installed,
# and never removes or overwrites the GRANULAR files of that name in src/
host_damping=0
if (test -e ../GRANULAR/fix_damping_cundall.cpp) then
  host_damping=1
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
  case ${file} in
    fix_damping_cundall.*)
      if (test $host_damping = 1) then
        continue
      fi
      ;;
  esac
  action ${file}
done

if (test $mode = 1) then
  if (test $host_damping = 1) then
    echo "  BONDGRAN: this LAMMPS has its own fix damping/cundall (GRANULAR package);"
    echo "            BONDGRAN's is not installed: make yes-granular to use it"
  fi
fi
