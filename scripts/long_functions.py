#!/usr/bin/env python3
"""Functions over 80 lines in lib/ at a git revision (a brace counter over the top-level
definitions of lib/**/*.cpp|h; string literals and // comments are skipped).
Usage: scripts/long_functions.py [REV]  (default HEAD). Prints length, file, line, head.
"""
import subprocess,sys,re
rev=sys.argv[1] if len(sys.argv) > 1 else "HEAD"
files=subprocess.run(['git','ls-tree','-r','--name-only',rev,'lib/'],capture_output=True,text=True).stdout.split()
long=[]
for f in files:
    if not f.endswith(('.cpp','.h')): continue
    src=subprocess.run(['git','show',f'{rev}:{f}'],capture_output=True,text=True).stdout.split('\n')
    i=0
    while i<len(src):
        l=src[i].rstrip()
        if re.search(r'\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[^{]+)?\{$', l) or re.search(r'^\S.*\) :.*\{$', l):
            # statement start
            k=i
            while k>0 and not re.search(r'[;{}]\s*$|^\s*$|^\s*//|^#', src[k-1]): k-=1
            head=src[k]
            ind=len(head)-len(head.lstrip())
            if ind<=2 and not re.match(r'^\s*(if|for|while|switch|catch|else|do|return)\b', head) and '[' not in head.split('(')[0] and ' = ' not in head.split('(')[0]:
                depth=0; j=i
                while j<len(src):
                    s=re.sub(r'"(\\.|[^"\\])*"|\'(\\.|[^\'\\])*\'','',src[j].split('//')[0])
                    depth+=s.count('{')-s.count('}')
                    if depth<=0: break
                    j+=1
                n=j-k+1
                if n>80: long.append((n,f,k+1,head.strip()[:60]))
                i=j
        i+=1
for x in sorted(long,reverse=True): print(*x)
print('count',len(long))
